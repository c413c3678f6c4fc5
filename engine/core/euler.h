// Roll, pitch, yaw (Z-Y-X intrinsic) <-> rotation of body B in world W (DESIGN.md §3).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace quadsim {

/// R_WB = Rz(yaw) Ry(pitch) Rx(roll); angles in radians.
inline Eigen::Quaterniond quatFromEuler(double roll_rad, double pitch_rad, double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

/// (roll, pitch, yaw) in radians; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
inline Eigen::Vector3d eulerFromQuat(const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d R = q_WB.normalized().toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace quadsim
