// Dryden turbulence, MIL-F-8785C low-altitude form (DESIGN.md §4; intensities and scale
// lengths in shared/reference/sensors.md): the intensity formulas, the exact discrete
// forming filters and the seeded process that drives them.
//
// The three components are in the mean-wind axes T: u along the horizontal direction of
// the mean wind, w up, v = w x u (to the left of the wind). MIL-F-8785C §3.7.2.3 aligns
// the low-altitude components with the horizontal mean wind and the vertical.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "engine/core/mersenne_twister.h"

namespace quadsim {

/// Turbulence preset: W20 (wind speed at 20 ft) 15 kt light, 30 kt moderate, 45 kt severe
/// (MIL-F-8785C fig. 10 / sensors.md); kExplicit takes the sigmas (and scales) as given.
enum class TurbulenceKind { kNone, kLight, kModerate, kSevere, kExplicit };

/// Immutable turbulence description (part of WindConfig).
struct TurbulenceConfig {
  TurbulenceKind kind = TurbulenceKind::kNone;
  // kExplicit only: standard deviations of u, v, w [m/s], constant with altitude.
  double sigma_u_mps = 0;
  double sigma_v_mps = 0;
  double sigma_w_mps = 0;
  // kExplicit only: scale lengths [m]; an unset one follows the altitude formula.
  std::optional<double> length_u_m;
  std::optional<double> length_v_m;
  std::optional<double> length_w_m;
  // Floor on the airspeed V in the filters (L / V is the correlation time; V -> 0 makes it
  // infinite and Taylor's frozen-field hypothesis meaningless). See Wind::velocity.
  double min_airspeed_mps = 1.0;
};

/// Altitude range where the low-altitude form is used; h is clamped into it. Below ~10 ft
/// the formulas degenerate (L_w = h -> 0), above 1000 ft MIL-F-8785C switches to the
/// medium/high-altitude form, which quadsim does not model.
inline constexpr double kDrydenMinAltitude_m = 10 * 0.3048;
inline constexpr double kDrydenMaxAltitude_m = 1000 * 0.3048;

/// Standard deviations and scale lengths of u, v, w (in that order) in the mean-wind axes.
struct DrydenParameters {
  Eigen::Vector3d sigma_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d length_m = Eigen::Vector3d::Ones();
};

/// W20 of a preset [m/s]; 0 for kNone and kExplicit.
double drydenW20_mps(TurbulenceKind kind);

/// MIL-F-8785C low-altitude intensities and scales at altitude h (clamped to
/// [kDrydenMinAltitude_m, kDrydenMaxAltitude_m]), with h in ft inside the formulas:
///   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
///   L_w = h,            L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
DrydenParameters drydenLowAltitude(double w20_mps, double altitude_m);

/// What the filters use at altitude h for a config: the preset formulas, or the explicit
/// sigmas with the given (or formula) scale lengths. All zero sigmas for kNone.
DrydenParameters drydenParameters(const TurbulenceConfig& config, double altitude_m);

/// Exact discretisation of the unit-variance first-order (u) forming filter
///   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
/// over one step of theta = V dt / L: z' = a z + b n, with a = exp(-theta),
/// b = sqrt(1 - a^2), n ~ N(0, 1). Stationary variance 1, autocorrelation exp(-V tau / L).
struct FirstOrderStep {
  explicit FirstOrderStep(double theta);
  double a;
  double b;
};

/// Exact discretisation of the unit-variance second-order (v, w) forming filter
///   H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L / V) s) / (1 + (L / V) s)^2
/// over one step of theta = V dt / L. The state z has identity stationary covariance,
/// dz/d(t V/L) = M z + noise with M = [[0, 1], [-1, -2]], the output is
/// y = (z1 + sqrt(3) z2) / 2, whose autocorrelation is (1 - theta/2) exp(-theta), the
/// Dryden transverse correlation (1 - xi / 2L) exp(-xi / L). One step:
/// z' = phi z + chol n, phi = exp(M theta), chol chol^T = I - phi phi^T computed from the
/// integral of the noise covariance (no cancellation for small theta).
struct SecondOrderStep {
  explicit SecondOrderStep(double theta);
  Eigen::Matrix2d phi;
  Eigen::Matrix2d chol;  // lower triangular
  Eigen::Matrix2d q;     // chol chol^T, the discrete noise covariance
};

/// Output row of the second-order filter: y = c . z.
inline Eigen::RowVector2d secondOrderOutput() {
  return Eigen::RowVector2d(0.5, 0.5 * 1.7320508075688772);
}

/// Unit normal deviates from std::mt19937_64's sequence (MersenneTwister64) by Box-Muller,
/// written out so the sequence does not depend on the standard library's
/// normal_distribution.
class UnitNormalSource {
 public:
  explicit UnitNormalSource(uint64_t seed) : engine_(seed) {}
  double next();

 private:
  MersenneTwister64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

/// The Dryden process: three unit-variance filters driven by the component's own generator,
/// scaled by the sigmas. The filter state starts in its stationary distribution, so there is
/// no start-up transient.
class DrydenTurbulence {
 public:
  /// `seed` is this component's own seed (already mixed with its name).
  DrydenTurbulence(const TurbulenceConfig& config, uint64_t seed, double dt_s);

  /// Turbulence (u, v, w) in the mean-wind axes [m/s] for the current filter state, at
  /// altitude h [m] (clamped).
  Eigen::Vector3d output(double altitude_m) const;

  /// Advances the filters by one dt at altitude h [m] and airspeed V [m/s] (floored at
  /// min_airspeed_mps); draws exactly five normals.
  void advance(double altitude_m, double airspeed_mps);

  const TurbulenceConfig& config() const { return config_; }

 private:
  TurbulenceConfig config_;
  double dt_s_;
  UnitNormalSource normal_;
  double z_u_ = 0;
  Eigen::Vector2d z_v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d z_w_ = Eigen::Vector2d::Zero();
  // The discretisation of the last step, reused while theta is unchanged.
  const DrydenParameters& parametersAt(double altitude_m) const;

  double theta_u_ = -1, theta_v_ = -1, theta_w_ = -1;
  mutable DrydenParameters params_;
  mutable double params_altitude_m_ = -1e300;
  FirstOrderStep step_u_{1.0};
  SecondOrderStep step_v_{1.0};
  SecondOrderStep step_w_{1.0};
};

}  // namespace quadsim
