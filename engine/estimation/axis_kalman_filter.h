// A three-state Kalman filter for one axis of translational motion driven by a measured
// acceleration: position p, velocity v and the error b of the acceleration input
// (a_true = a_in - b). Shared by the altitude filter (baro) and the horizontal position
// filter (GPS). Discretisation of the white-acceleration / random-walk-bias model as in
// Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and Navigation"
// (2001), §6.2 (continuous white noise acceleration model).
#pragma once

#include <Eigen/Core>

namespace quadsim {

/// Noise figures of one axis; densities are continuous-time.
struct AxisKalmanNoise {
  double accel_noise_mps2_rthz = 0.05;  // white noise on the acceleration input
  double bias_rw_mps3_rthz = 0.01;      // random walk of the input error b
};

/// State and covariance of one axis. Plain value type, so it can be stored and replayed.
class AxisKalmanFilter {
 public:
  AxisKalmanFilter() = default;
  /// Sets the state to (p, v, b) with standard deviations sigma_{p,v,b} (uncorrelated).
  void reset(double p, double v, double b, double sigma_p, double sigma_v, double sigma_b);

  /// Propagates over dt_s with the measured acceleration a_in (a_true = a_in - b).
  void predict(double a_in, double dt_s, const AxisKalmanNoise& noise);
  /// Scalar update with a position measurement of standard deviation sigma_m.
  void updatePosition(double p_meas, double sigma_m);
  /// Scalar update with a velocity measurement of standard deviation sigma_mps.
  void updateVelocity(double v_meas, double sigma_mps);
  /// Adds db to the input-error state (a bookkeeping transfer, no covariance change).
  void shiftBias(double db) { x_(2) += db; }

  double p() const { return x_(0); }
  double v() const { return x_(1); }
  double b() const { return x_(2); }
  const Eigen::Vector3d& x() const { return x_; }
  const Eigen::Matrix3d& P() const { return P_; }

 private:
  void updateScalar(int index, double meas, double variance);

  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
};

}  // namespace quadsim
