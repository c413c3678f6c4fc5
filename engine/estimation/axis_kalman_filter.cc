#include "engine/estimation/axis_kalman_filter.h"

namespace quadsim {

void AxisKalmanFilter::reset(double p, double v, double b, double sigma_p, double sigma_v,
                             double sigma_b) {
  x_ = Eigen::Vector3d(p, v, b);
  P_ = Eigen::Vector3d(sigma_p * sigma_p, sigma_v * sigma_v, sigma_b * sigma_b).asDiagonal();
}

void AxisKalmanFilter::predict(double a_in, double dt_s, const AxisKalmanNoise& noise) {
  const double dt = dt_s;
  const double h = 0.5 * dt * dt;
  // x+ = F x + G a_in with a_true = a_in - b:
  //   F = [1 dt -h; 0 1 -dt; 0 0 1], G = [h; dt; 0], h = dt^2 / 2.
  const double u = a_in - x_(2);
  x_(0) += dt * x_(1) + h * u;
  x_(1) += dt * u;
  // P+ = F P F' + Q, written out for this F (it runs three times per IMU sample): first the
  // rows M = F P, then the columns M F'. P stays symmetric, so only the upper half is formed.
  const Eigen::Matrix3d& P = P_;
  const double m00 = P(0, 0) + dt * P(1, 0) - h * P(2, 0);
  const double m01 = P(0, 1) + dt * P(1, 1) - h * P(2, 1);
  const double m02 = P(0, 2) + dt * P(1, 2) - h * P(2, 2);
  const double m11 = P(1, 1) - dt * P(2, 1);
  const double m12 = P(1, 2) - dt * P(2, 2);
  const double m22 = P(2, 2);
  // Q: white acceleration of density q_a on (p, v) (Bar-Shalom eq. 6.2.2-12), and a random
  // walk of density q_b on b.
  const double qa = noise.accel_noise_mps2_rthz * noise.accel_noise_mps2_rthz;
  const double qb = noise.bias_rw_mps3_rthz * noise.bias_rw_mps3_rthz;
  const double p00 = m00 + dt * m01 - h * m02 + qa * dt * h * (2.0 / 3.0);
  const double p01 = m01 - dt * m02 + qa * h;
  const double p02 = m02;
  const double p11 = m11 - dt * m12 + qa * dt;
  const double p12 = m12;
  const double p22 = m22 + qb * dt;
  P_ << p00, p01, p02,
        p01, p11, p12,
        p02, p12, p22;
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
