#include "engine/estimation/attitude_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"
#include "engine/core/euler.h"

namespace quadsim {
namespace {
void require(bool ok, const char* field, double value, const char* what) {
  requireSetting(ok, "AttitudeFilterConfig.", field, value, what);
}

double wrapPi(double a) { return std::remainder(a, 2 * kPi); }

// Unit quaternion of the rotation vector phi (exact exponential map).
Eigen::Quaterniond expRotation(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

void clampEach(Eigen::Vector3d* v, double limit) {
  for (int i = 0; i < 3; ++i) (*v)(i) = std::clamp((*v)(i), -limit, limit);
}
}  // namespace

void AttitudeFilterConfig::validate() const {
  require(kp_accel_per_s >= 0, "kp_accel_per_s", kp_accel_per_s, ">= 0");
  require(kp_mag_per_s >= 0, "kp_mag_per_s", kp_mag_per_s, ">= 0");
  require(ki_per_s2 >= 0, "ki_per_s2", ki_per_s2, ">= 0");
  require(accel_reject_fraction > 0, "accel_reject_fraction", accel_reject_fraction, "> 0");
  require(gyro_bias_limit_radps >= 0, "gyro_bias_limit_radps", gyro_bias_limit_radps, ">= 0");
  require(accel_bias_tau_s >= 0, "accel_bias_tau_s", accel_bias_tau_s, ">= 0");
  require(accel_bias_limit_mps2 >= 0, "accel_bias_limit_mps2", accel_bias_limit_mps2, ">= 0");
  require(drag_per_s.x() >= 0, "drag_per_s.x", drag_per_s.x(), ">= 0");
  require(drag_per_s.y() >= 0, "drag_per_s.y", drag_per_s.y(), ">= 0");
}

AttitudeFilter::AttitudeFilter(const AttitudeFilterConfig& config,
                               const Eigen::Vector3d& field_W_gauss, double gravity_mps2)
    : config_(config),
      field_W_gauss_(field_W_gauss),
      ref_heading_rad_(std::atan2(field_W_gauss.y(), field_W_gauss.x())),
      gravity_mps2_(gravity_mps2) {
  config_.validate();
  if (field_W_gauss.head<2>().norm() <= 0)
    throw std::invalid_argument("AttitudeFilter: reference field has no horizontal part");
}

void AttitudeFilter::setState(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& gyro_bias_B) {
  q_WB_ = q_WB.normalized();
  gyro_bias_B_ = gyro_bias_B;
  clampEach(&gyro_bias_B_, config_.gyro_bias_limit_radps);
}

void AttitudeFilter::initialise(const Eigen::Vector3d& f_B, const Eigen::Vector3d& m_B,
                                const Eigen::Vector3d& gyro_bias_B) {
  // At rest f_B = R_WB^T (0, 0, g) = g (-sin pitch, sin roll cos pitch, cos roll cos pitch).
  const Eigen::Vector3d s_B = correctedSpecificForce_B(f_B);
  const double roll = std::atan2(s_B.y(), s_B.z());
  const double pitch = std::atan2(-s_B.x(), std::hypot(s_B.y(), s_B.z()));
  // Yaw: with m_h = Ry(pitch) Rx(roll) m_B, m_W = Rz(yaw) m_h, so the heading of m_W equals
  // yaw + heading of m_h.
  const Eigen::Vector3d m_h = quatFromEuler(roll, pitch, 0) * m_B;
  const double yaw = wrapPi(ref_heading_rad_ - std::atan2(m_h.y(), m_h.x()));
  q_WB_ = quatFromEuler(roll, pitch, yaw);
  gyro_bias_B_ = gyro_bias_B;
  clampEach(&gyro_bias_B_, config_.gyro_bias_limit_radps);
}

Eigen::Vector3d AttitudeFilter::updateImu(double dt_s, const Eigen::Vector3d& gyro_B,
                                          const Eigen::Vector3d& f_B,
                                          const Eigen::Vector3d* a_err_W,
                                          const Eigen::Vector3d& v_B) {
  // Measured and predicted direction of the specific force (body).
  const Eigen::Vector3d s_B = correctedSpecificForce_B(f_B);
  Eigen::Vector3d e_B = Eigen::Vector3d::Zero();
  if (s_B.norm() > 1e-6) {
    const Eigen::Vector3d v = s_B.normalized();
    Eigen::Vector3d v_hat;
    double weight = 1;
    if (a_err_W != nullptr) {
      // a_true - g_W = R s_B - a_err_W.
      v_hat = s_B - q_WB_.conjugate() * (*a_err_W);
    } else {
      v_hat = q_WB_.conjugate() * Eigen::Vector3d::UnitZ();
      const double dev = std::abs(s_B.norm() - gravity_mps2_);
      weight = std::clamp(1 - dev / (config_.accel_reject_fraction * gravity_mps2_), 0.0, 1.0);
    }
    if (v_hat.norm() > 1e-6) e_B = weight * v.cross(v_hat.normalized());
  }

  // Mahony 2008 eq. (32), integrated with the exact exponential over dt.
  const Eigen::Vector3d correction_B = config_.kp_accel_per_s * e_B;
  const Eigen::Vector3d w_B = gyro_B - gyro_bias_B_ + correction_B;
  gyro_bias_B_ -= config_.ki_per_s2 * e_B * dt_s;
  clampEach(&gyro_bias_B_, config_.gyro_bias_limit_radps);
  const Eigen::Vector3d phi_W = q_WB_ * (correction_B * dt_s);
  q_WB_ = (q_WB_ * expRotation(w_B * dt_s)).normalized();

  // Body x, y accelerometer bias: f_xy should be -mu v_B (see the header).
  if (config_.accel_bias_tau_s > 0) {
    const double k = std::min(1.0, dt_s / config_.accel_bias_tau_s);
    for (int i = 0; i < 2; ++i) {
      const double b_meas = f_B(i) + config_.drag_per_s(i) * v_B(i);
      accel_bias_B_(i) += k * (b_meas - accel_bias_B_(i));
    }
    clampEach(&accel_bias_B_, config_.accel_bias_limit_mps2);
  }
  return phi_W;
}

double AttitudeFilter::headingError_rad(const Eigen::Vector3d& m_B) const {
  const Eigen::Vector3d m_W = q_WB_ * m_B;
  if (m_W.head<2>().norm() < 1e-9) return 0;
  return wrapPi(ref_heading_rad_ - std::atan2(m_W.y(), m_W.x()));
}

Eigen::Vector3d AttitudeFilter::updateMag(double dt_s, const Eigen::Vector3d& m_B) {
  // Yaw only: rotate about world z (left multiplication), which keeps R^T z_W unchanged.
  const double e = headingError_rad(m_B);
  const Eigen::Vector3d phi_W = Eigen::Vector3d::UnitZ() * (config_.kp_mag_per_s * e * dt_s);
  q_WB_ = (expRotation(phi_W) * q_WB_).normalized();
  // The same error drives the gyro-bias integrator, expressed in body axes.
  const Eigen::Vector3d e_B = q_WB_.conjugate() * (Eigen::Vector3d::UnitZ() * e);
  gyro_bias_B_ -= config_.ki_per_s2 * e_B * dt_s;
  clampEach(&gyro_bias_B_, config_.gyro_bias_limit_radps);
  return phi_W;
}

}  // namespace quadsim
