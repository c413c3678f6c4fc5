// The one place where Bullet and Eigen types meet. Bullet runs in double precision
// (bullet-float64, BT_USE_DOUBLE_PRECISION); a single-precision build does not compile.
#pragma once

#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btVector3.h>

#include <Eigen/Geometry>
#include <type_traits>

static_assert(std::is_same_v<btScalar, double>,
              "quadsim needs Bullet in double precision (link bullet-float64, define "
              "BT_USE_DOUBLE_PRECISION)");

namespace quadsim {

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// Bullet orders quaternion arguments (x, y, z, w); Eigen's constructor takes (w, x, y, z).
inline btQuaternion toBt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
inline Eigen::Quaterniond toEigen(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

inline btMatrix3x3 toBt(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}

}  // namespace quadsim
