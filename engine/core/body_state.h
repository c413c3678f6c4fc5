// Kinematic state of a vehicle's rigid body.
#pragma once

#include <Eigen/Geometry>

namespace quadsim {

/// Pose and twist of body B (CoM, FLU axes) in world W (ENU).
struct BodyState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();    // CoM position [m]
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // CoM velocity, world axes [m/s]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // body rates p, q, r [rad/s]
};

}  // namespace quadsim
