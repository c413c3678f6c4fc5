#include "engine/physics/dryden.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/errors.h"

namespace quadsim {
namespace {

constexpr double kMetrePerFoot = 0.3048;
constexpr double kMpsPerKnot = 1852.0 / 3600.0;

// I_n(theta) = integral_0^theta u^n exp(-2u) du for n = 0, 1, 2. Below theta = 1 a power
// series (the closed forms cancel catastrophically for small theta: I_2 ~ theta^3 / 3 is a
// difference of terms near 1/4); above it the closed forms.
Eigen::Vector3d expIntegrals(double theta) {
  Eigen::Vector3d out;
  if (theta < 1.0) {
    // integral of u^n sum_k (-2u)^k / k! = sum_k (-2)^k theta^(n+k+1) / (k! (n+k+1)).
    for (int n = 0; n < 3; ++n) {
      double power = std::pow(theta, n + 1);  // (-2)^k theta^(n+k+1) / k!
      double sum = 0;
      for (int k = 0; k < 60; ++k) {
        const double term = power / (n + k + 1);
        sum += term;
        if (std::abs(term) <= 1e-18 * std::abs(sum)) break;
        power *= -2.0 * theta / (k + 1);
      }
      out[n] = sum;
    }
    return out;
  }
  const double e = std::exp(-2.0 * theta);
  out[0] = 0.5 * (1.0 - e);
  out[1] = 0.25 - e * (0.5 * theta + 0.25);
  out[2] = 0.25 - e * (0.5 * theta * theta + 0.5 * theta + 0.25);
  return out;
}

}  // namespace

double drydenW20_mps(TurbulenceKind kind) {
  switch (kind) {
    case TurbulenceKind::kLight: return 15 * kMpsPerKnot;
    case TurbulenceKind::kModerate: return 30 * kMpsPerKnot;
    case TurbulenceKind::kSevere: return 45 * kMpsPerKnot;
    case TurbulenceKind::kNone:
    case TurbulenceKind::kExplicit: return 0;
  }
  return 0;
}

DrydenParameters drydenLowAltitude(double w20_mps, double altitude_m) {
  // MIL-F-8785C §3.7.2.3 low altitude (h < 1000 ft), h in ft; sigma in the unit of W20.
  const double h_m = std::clamp(altitude_m, kDrydenMinAltitude_m, kDrydenMaxAltitude_m);
  const double h_ft = h_m / kMetrePerFoot;
  const double base = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w20_mps;
  const double sigma_uv = sigma_w / std::pow(base, 0.4);
  const double length_uv_ft = h_ft / std::pow(base, 1.2);
  DrydenParameters p;
  p.sigma_mps = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  p.length_m = Eigen::Vector3d(length_uv_ft, length_uv_ft, h_ft) * kMetrePerFoot;
  return p;
}

DrydenParameters drydenParameters(const TurbulenceConfig& config, double altitude_m) {
  switch (config.kind) {
    case TurbulenceKind::kNone: return drydenLowAltitude(0.0, altitude_m);
    case TurbulenceKind::kLight:
    case TurbulenceKind::kModerate:
    case TurbulenceKind::kSevere: return drydenLowAltitude(drydenW20_mps(config.kind), altitude_m);
    case TurbulenceKind::kExplicit: break;
  }
  DrydenParameters p = drydenLowAltitude(0.0, altitude_m);
  p.sigma_mps = Eigen::Vector3d(config.sigma_u_mps, config.sigma_v_mps, config.sigma_w_mps);
  if (config.length_u_m) p.length_m.x() = *config.length_u_m;
  if (config.length_v_m) p.length_m.y() = *config.length_v_m;
  if (config.length_w_m) p.length_m.z() = *config.length_w_m;
  return p;
}

FirstOrderStep::FirstOrderStep(double theta)
    : a(std::exp(-theta)), b(std::sqrt(-std::expm1(-2.0 * theta))) {
  QUADSIM_DEMAND(theta > 0);
}

SecondOrderStep::SecondOrderStep(double theta) {
  QUADSIM_DEMAND(theta > 0);
  // exp(M theta) for M = [[0, 1], [-1, -2]] (double eigenvalue -1):
  // exp(-theta) (I + (M + I) theta).
  const double e = std::exp(-theta);
  phi << e * (1 + theta), e * theta, -e * theta, e * (1 - theta);
  // Noise enters z2 with intensity 4 (so that M + M^T + B B^T = 0, identity stationary
  // covariance); q = 4 integral_0^theta c(u) c(u)^T du with c(u) = exp(-u) (u, 1 - u),
  // the second column of exp(M u).
  const Eigen::Vector3d I = expIntegrals(theta);
  const double q11 = 4 * I[2];
  const double q12 = 4 * (I[1] - I[2]);
  const double q22 = 4 * (I[0] - 2 * I[1] + I[2]);
  q << q11, q12, q12, q22;
  const double l11 = std::sqrt(q11);
  const double l21 = l11 > 0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
  chol << l11, 0, l21, l22;
}

double UnitNormalSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller on two 53-bit uniforms; u1 in (0, 1] so the log is finite.
  constexpr double kTwoPow53 = 9007199254740992.0;
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) / kTwoPow53;
  const double u2 = static_cast<double>(engine_() >> 11) / kTwoPow53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

DrydenTurbulence::DrydenTurbulence(const TurbulenceConfig& config, uint64_t seed, double dt_s)
    : config_(config), dt_s_(dt_s), normal_(seed) {
  QUADSIM_DEMAND(dt_s > 0);
  QUADSIM_DEMAND(config.min_airspeed_mps > 0);
  // Stationary start: identity covariance for every unit-variance state.
  z_u_ = normal_.next();
  z_v_.x() = normal_.next();
  z_v_.y() = normal_.next();
  z_w_.x() = normal_.next();
  z_w_.y() = normal_.next();
}

const DrydenParameters& DrydenTurbulence::parametersAt(double altitude_m) const {
  // The intensities and scale lengths change slowly with altitude (powers of h): they are
  // re-evaluated when the altitude has moved 5 cm from where they were last computed, not
  // on every tick (std::pow dominated the tick before).
  if (!(std::abs(altitude_m - params_altitude_m_) <= 0.05)) {
    params_ = drydenParameters(config_, altitude_m);
    params_altitude_m_ = altitude_m;
  }
  return params_;
}

namespace {
// True when theta moved more than 0.1 % from the value the step was computed for.
bool stale(double theta, double computed_for) {
  return !(std::abs(theta - computed_for) <= 1e-3 * computed_for);
}
}  // namespace

Eigen::Vector3d DrydenTurbulence::output(double altitude_m) const {
  const DrydenParameters& p = parametersAt(altitude_m);
  const Eigen::RowVector2d c = secondOrderOutput();
  return Eigen::Vector3d(p.sigma_mps.x() * z_u_, p.sigma_mps.y() * c.dot(z_v_),
                         p.sigma_mps.z() * c.dot(z_w_));
}

void DrydenTurbulence::advance(double altitude_m, double airspeed_mps) {
  const DrydenParameters& p = parametersAt(altitude_m);
  const double V = std::max(airspeed_mps, config_.min_airspeed_mps);
  const Eigen::Vector3d theta = (V * dt_s_) * p.length_m.cwiseInverse();
  // The discrete steps are recomputed only when theta = V dt / L has moved by 0.1 %.
  if (stale(theta.x(), theta_u_)) {
    step_u_ = FirstOrderStep(theta.x());
    theta_u_ = theta.x();
  }
  if (stale(theta.y(), theta_v_)) {
    step_v_ = SecondOrderStep(theta.y());
    theta_v_ = theta.y();
  }
  if (stale(theta.z(), theta_w_)) {
    step_w_ = SecondOrderStep(theta.z());
    theta_w_ = theta.z();
  }
  // Fixed draw order: u, then v (2), then w (2); one statement each, since the order of
  // evaluation of function arguments is unspecified.
  const double n_u = normal_.next();
  Eigen::Vector2d n_v, n_w;
  n_v.x() = normal_.next();
  n_v.y() = normal_.next();
  n_w.x() = normal_.next();
  n_w.y() = normal_.next();
  z_u_ = step_u_.a * z_u_ + step_u_.b * n_u;
  z_v_ = step_v_.phi * z_v_ + step_v_.chol * n_v;
  z_w_ = step_w_.phi * z_w_ + step_w_.chol * n_w;
}

}  // namespace quadsim
