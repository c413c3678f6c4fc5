// Attitude from gyro, accelerometer and magnetometer (DESIGN.md §4 Estimator): the explicit
// complementary filter on SO(3) with gyro-bias estimation of Mahony, Hamel, Pflimlin,
// "Nonlinear complementary filters on the special orthogonal group", IEEE TAC 53(5), 2008,
// eq. (32): q_dot = 1/2 q (x) (w_y - b + kP w_mes), b_dot = -kI w_mes, with
// w_mes = sum_i k_i v_i x v_hat_i over measured directions v_i (body) and their
// predictions v_hat_i = R^T v0_i.
//
// Accelerometer (roll/pitch): v = f_B / |f_B| against the predicted direction of the
// specific force. Unaided, that is world up (the vehicle is assumed unaccelerated) and the
// correction is de-weighted as |f_B| departs from g. Aided, the caller passes the estimated
// error of the IMU-derived world acceleration (from the GPS position filter), so the
// prediction is R^T (a_W - g_W) with the GPS-observed acceleration; then no de-weighting.
//
// Magnetometer (yaw only): the measured field is rotated to W with the current attitude,
// its horizontal part compared with the reference declination, and the heading error
// applied as a rotation about world z, which leaves roll and pitch untouched.
//
// Accelerometer bias (body x, y): on a multirotor whose rotor axes are body z, the
// horizontal specific force is only drag, f_xy = -mu v_B (Leishman, Macdonald, Beard,
// McLain, "Quadrotors and accelerometers: state estimation with an improved dynamic
// model", IEEE Control Systems 34(1), 2014). A slow first-order tracker of
// f_xy + mu v_B therefore estimates the bias, which otherwise shows as a tilt error of
// b / g (1.1 deg per axis for the default 0.196 m/s^2 turn-on bias).
#pragma once

#include <Eigen/Geometry>

namespace quadsim {

/// Defaults: crossover of the accelerometer loop at 0.5 rad/s and of the magnetometer at
/// 0.5 rad/s (Mahony 2008 §VI uses kP 1, kI 0.3 with a noisier IMU); kI sets the bias
/// integrator well below crossover. The bias tracker is off by default (see accel_bias_tau_s).
struct AttitudeFilterConfig {
  double kp_accel_per_s = 0.5;
  double kp_mag_per_s = 0.5;
  double ki_per_s2 = 0.02;
  // Unaided: weight 1 - ||f| - g| / (accel_reject_fraction g), clamped to [0, 1].
  double accel_reject_fraction = 0.2;
  double gyro_bias_limit_radps = 0.1;      // |b| clamp per axis
  // Body x, y bias tracker; 0 = off, the default: it takes all sideways specific force
  // beyond drag against the *ground* velocity as bias, so in wind (drag against the air)
  // it tilts the estimate: measured in takeoff_hover_land (light turbulence), roll error
  // RMS 0.53-0.61 deg over seeds with it off, up to 1.13 deg with it on (tau 10 s). The
  // level-at-start calibration removes the turn-on bias either way.
  double accel_bias_tau_s = 0.0;
  double accel_bias_limit_mps2 = 1.0;      // |b| clamp per axis (5 sigma of the default)
  Eigen::Vector2d drag_per_s = Eigen::Vector2d::Zero();  // mu = body drag / mass, x and y

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

class AttitudeFilter {
 public:
  /// field_W_gauss: the reference magnetic field in W (ENU), engine/magnetometer.h.
  AttitudeFilter(const AttitudeFilterConfig& config, const Eigen::Vector3d& field_W_gauss,
                 double gravity_mps2);

  /// Attitude from a specific force and a field measured at rest (TRIAD-like: roll and
  /// pitch from f_B, yaw from the tilt-compensated field), gyro bias b_g.
  void initialise(const Eigen::Vector3d& f_B, const Eigen::Vector3d& m_B,
                  const Eigen::Vector3d& gyro_bias_B);
  /// Sets the attitude and gyro bias directly (a filter that has converged in flight).
  void setState(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& gyro_bias_B);
  /// Sets the body x, y accelerometer bias (z is unused).
  void setAccelBias(const Eigen::Vector3d& b_B) { accel_bias_B_ = Eigen::Vector3d(b_B.x(), b_B.y(), 0); }

  /// One IMU sample over dt_s. a_err_W: when non-null, the estimated error of the IMU-derived
  /// world acceleration (a_in - a_true, W) that makes the correction aided. v_B: estimated
  /// velocity in body axes, for the drag term of the bias tracker. Returns the rotation
  /// vector (W) of the correction part applied in this step.
  Eigen::Vector3d updateImu(double dt_s, const Eigen::Vector3d& gyro_B,
                            const Eigen::Vector3d& f_B, const Eigen::Vector3d* a_err_W,
                            const Eigen::Vector3d& v_B);
  /// One magnetometer sample; dt_s is the magnetometer period. Returns the rotation vector
  /// (W, about z) of the correction.
  Eigen::Vector3d updateMag(double dt_s, const Eigen::Vector3d& m_B);

  const Eigen::Quaterniond& q_WB() const { return q_WB_; }
  const Eigen::Vector3d& referenceField_W_gauss() const { return field_W_gauss_; }
  const Eigen::Vector3d& gyroBias_B() const { return gyro_bias_B_; }
  const Eigen::Vector3d& accelBias_B() const { return accel_bias_B_; }
  /// Specific force minus the estimated accelerometer bias, body [m/s^2].
  Eigen::Vector3d correctedSpecificForce_B(const Eigen::Vector3d& f_B) const {
    return f_B - accel_bias_B_;
  }
  /// Heading error (reference minus measured field direction, about world z) [rad].
  double headingError_rad(const Eigen::Vector3d& m_B) const;

 private:
  AttitudeFilterConfig config_;
  Eigen::Vector3d field_W_gauss_;
  double ref_heading_rad_;  // angle of the horizontal reference field from +x (east)
  double gravity_mps2_;
  Eigen::Quaterniond q_WB_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_B_ = Eigen::Vector3d::Zero();
};

}  // namespace quadsim
