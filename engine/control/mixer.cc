#include "engine/control/mixer.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadsim {
namespace {

// Largest g in [0, 1] such that base + g * delta stays within [0, f_max] per element,
// assuming base already does.
double largestFittingScale(const RotorVector& base, const RotorVector& delta,
                           const Eigen::VectorXd& f_max) {
  double g = 1.0;
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    if (delta[i] > 0) g = std::min(g, (f_max[i] - base[i]) / delta[i]);
    if (delta[i] < 0) g = std::min(g, -base[i] / delta[i]);
  }
  return std::clamp(g, 0.0, 1.0);
}

// The interval of c for which f + c u stays within [0, f_max]; empty when lo > hi.
void collectiveRange(const RotorVector& f, const RotorVector& u,
                     const Eigen::VectorXd& f_max, double* lo, double* hi) {
  *lo = -std::numeric_limits<double>::infinity();
  *hi = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    if (u[i] > 1e-12) {
      *lo = std::max(*lo, -f[i] / u[i]);
      *hi = std::min(*hi, (f_max[i] - f[i]) / u[i]);
    } else if (u[i] < -1e-12) {
      *lo = std::max(*lo, (f_max[i] - f[i]) / u[i]);
      *hi = std::min(*hi, -f[i] / u[i]);
    } else if (f[i] < -1e-9 || f[i] > f_max[i] + 1e-9) {
      *lo = 1;  // this rotor cannot be fixed by a collective shift
      *hi = 0;
    }
  }
}

}  // namespace

Mixer::Mixer(const VehicleConfig& vehicle) {
  const size_t n = vehicle.rotors.size();
  if (n > static_cast<size_t>(kMaxRotors))
    throw std::invalid_argument("vehicle " + vehicle.name + ": " + std::to_string(n) +
                                " rotors, at most " + std::to_string(kMaxRotors));
  B_.resize(4, static_cast<Eigen::Index>(n));
  f_max_.resize(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) {
    const RotorConfig& r = vehicle.rotors[i];
    const MotorConfig& m = r.motor;
    motors_.push_back(m);
    const bool quadratic = m.thrust_model == ThrustModel::kQuadratic;
    const double kappa = quadratic ? m.km_Nms2 / m.kf_Ns2 : m.c_Nm / m.a_N;
    const double s = spinSign(r.spin);
    const Eigen::Vector3d tau = r.p_BR_B.cross(r.axis_B) - s * kappa * r.axis_B;
    const auto c = static_cast<Eigen::Index>(i);
    B_(0, c) = r.axis_B.z();
    B_.block<3, 1>(1, c) = tau;
    const double omega_max = std::min(m.omega_max_radps, m.cr_radps + m.omega_b_radps);
    f_max_[c] = quadratic ? m.kf_Ns2 * omega_max * omega_max : m.a_N * ((omega_max - m.omega_b_radps) / m.cr_radps) + m.b_N;
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(B_);
  if (cod.rank() < 4)
    throw std::invalid_argument("vehicle " + vehicle.name +
                                ": rotor geometry cannot control thrust, roll, pitch and yaw "
                                "independently (allocation rank " +
                                std::to_string(cod.rank()) + " < 4)");
  B_pinv_ = cod.pseudoInverse();
  f_max_nominal_ = f_max_;
  rebuild(B_);
}

void Mixer::rebuild(const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd B3 = B.topRows(3);
  B3_pinv_ = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B3).pseudoInverse();
  const Eigen::VectorXd y = B.row(3).transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(B.cols(), B.cols());
  yaw_null_ = (I - B3_pinv_ * B3) * y;
  const double g = y.dot(yaw_null_);
  yaw_gain_ = g > 1e-12 ? g : 0.0;
}

bool Mixer::setAvailable(const std::vector<bool>& available) {
  if (available.size() != static_cast<size_t>(B_.cols())) return false;
  Eigen::MatrixXd B = B_;
  Eigen::VectorXd f_max = f_max_nominal_;
  for (size_t i = 0; i < available.size(); ++i) {
    if (available[i]) continue;
    B.col(static_cast<Eigen::Index>(i)).setZero();
    f_max[static_cast<Eigen::Index>(i)] = 0;
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(B);
  if (cod.rank() < 4) return false;
  B_pinv_ = cod.pseudoInverse();
  f_max_ = f_max;
  rebuild(B);
  return true;
}

double Mixer::maxCollectiveThrust_N() const { return B_.row(0).dot(f_max_); }

RotorVector Mixer::allocate(double thrust_N, const Eigen::Vector3d& tau_B) const {
  const RotorVector u = B3_pinv_.col(0);  // rotor thrusts per newton of collective
  const RotorVector f_rp = B3_pinv_.col(1) * tau_B.x() + B3_pinv_.col(2) * tau_B.y();

  // 1. Collective + roll/pitch: shift the collective as little as possible; if no shift
  //    fits, shrink roll/pitch until one does (bisection on the scale).
  RotorVector f = u * thrust_N + f_rp;
  double lo = 0, hi = 0;
  collectiveRange(f, u, f_max_, &lo, &hi);
  if (lo > hi) {
    double fits = 0, fails = 1;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (fits + fails);
      collectiveRange(u * thrust_N + mid * f_rp, u, f_max_, &lo, &hi);
      (lo <= hi ? fits : fails) = mid;
    }
    f = u * thrust_N + fits * f_rp;
    collectiveRange(f, u, f_max_, &lo, &hi);
  }
  f += std::clamp(0.0, lo, hi) * u;
  f = f.cwiseMax(0.0).cwiseMin(f_max_);

  // 2. Yaw with what headroom is left, in the null space of thrust, roll and pitch; it also
  //    cancels the yaw torque the thrust distribution itself makes (asymmetric frames).
  if (yaw_gain_ > 0) {
    const double yaw_now = B_.row(3).dot(f);
    const RotorVector f_yaw = yaw_null_ * ((tau_B.z() - yaw_now) / yaw_gain_);
    f += largestFittingScale(f, f_yaw, f_max_) * f_yaw;
  }
  return f.cwiseMax(0.0).cwiseMin(f_max_);
}

double Mixer::throttleForThrust(size_t i, double f_N) const {
  const MotorConfig& m = motors_.at(i);
  double omega_or_sigma = 0;
  if (m.thrust_model == ThrustModel::kQuadratic) {
    const double omega = std::sqrt(std::max(f_N, 0.0) / m.kf_Ns2);
    omega_or_sigma = (omega - m.omega_b_radps) / m.cr_radps;
  } else {
    omega_or_sigma = f_N > 0 ? (f_N - m.b_N) / m.a_N : 0.0;
  }
  return std::clamp(omega_or_sigma, 0.0, 1.0);
}

std::vector<double> Mixer::mix(double thrust_N, const Eigen::Vector3d& tau_B) const {
  std::vector<double> sigma;
  mix(thrust_N, tau_B, &sigma);
  return sigma;
}

void Mixer::mix(double thrust_N, const Eigen::Vector3d& tau_B, std::vector<double>* sigma) const {
  const RotorVector f = allocate(thrust_N, tau_B);
  sigma->resize(static_cast<size_t>(f.size()));
  for (size_t i = 0; i < sigma->size(); ++i)
    (*sigma)[i] = throttleForThrust(i, f[static_cast<Eigen::Index>(i)]);
}

std::vector<double> hoverSpeeds_radps(const VehicleConfig& vehicle, double gravity_mps2) {
  const std::vector<double> sigma = Mixer(vehicle).mix(vehicle.mass_kg * gravity_mps2, Eigen::Vector3d::Zero());
  std::vector<double> omega(sigma.size());
  for (size_t i = 0; i < sigma.size(); ++i) {
    const MotorConfig& m = vehicle.rotors[i].motor;
    omega[i] = std::clamp(m.cr_radps * sigma[i] + m.omega_b_radps, m.omega_min_radps, m.omega_max_radps);
  }
  return omega;
}

}  // namespace quadsim
