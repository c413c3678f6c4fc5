#include "engine/axis_kalman_filter.h"

namespace quadsim {

void AxisKalmanFilter::reset(double p, double v, double b, double sigma_p, double sigma_v,
                             double sigma_b) {
  x_ = Eigen::Vector3d(p, v, b);
  P_ = Eigen::Vector3d(sigma_p * sigma_p, sigma_v * sigma_v, sigma_b * sigma_b).asDiagonal();
}

void AxisKalmanFilter::predict(double a_in, double dt_s, const AxisKalmanNoise& noise) {
  const double dt = dt_s;
  const double dt2 = dt * dt;
  // x+ = F x + G a_in with a_true = a_in - b.
  Eigen::Matrix3d F;
  F << 1, dt, -0.5 * dt2,
       0, 1, -dt,
       0, 0, 1;
  const Eigen::Vector3d G(0.5 * dt2, dt, 0);
  x_ = F * x_ + G * a_in;
  // Q: white acceleration of density q_a on (p, v) (Bar-Shalom eq. 6.2.2-12), and a random
  // walk of density q_b on b.
  const double qa = noise.accel_noise_mps2_rthz * noise.accel_noise_mps2_rthz;
  const double qb = noise.bias_rw_mps3_rthz * noise.bias_rw_mps3_rthz;
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q(0, 0) = qa * dt2 * dt / 3;
  Q(0, 1) = Q(1, 0) = qa * dt2 / 2;
  Q(1, 1) = qa * dt;
  Q(2, 2) = qb * dt;
  P_ = F * P_ * F.transpose() + Q;
}

void AxisKalmanFilter::updatePosition(double p_meas, double sigma_m) {
  updateScalar(0, p_meas, sigma_m * sigma_m);
}

void AxisKalmanFilter::updateVelocity(double v_meas, double sigma_mps) {
  updateScalar(1, v_meas, sigma_mps * sigma_mps);
}

void AxisKalmanFilter::updateScalar(int index, double meas, double variance) {
  // H selects one state: S = P_ii + R, K = P_{:,i} / S; Joseph-free form, then symmetrised.
  const double S = P_(index, index) + variance;
  const Eigen::Vector3d K = P_.col(index) / S;
  x_ += K * (meas - x_(index));
  const Eigen::RowVector3d Prow = P_.row(index);
  P_ -= K * Prow;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

}  // namespace quadsim
