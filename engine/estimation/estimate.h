// What the flight controller believes about the vehicle: the estimator's output, or the
// truth when the scenario says `estimator: truth`.
#pragma once

#include <Eigen/Geometry>

namespace quadsim {

struct Estimate {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();    // CoM position, world ENU [m]
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // velocity, world ENU [m/s]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // body rates FLU [rad/s]
};

}  // namespace quadsim
