// Wind at the vehicle (DESIGN.md §4): constant mean + step/ramped gusts + Dryden
// turbulence, world ENU. The Simulation evaluates it at 100 Hz (every tick when the physics
// runs slower) before the force phase and holds it in between; the Vehicle's body drag then
// acts on the velocity relative to this air velocity.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/physics/dryden.h"

namespace quadsim {

/// One gust, world ENU. It lasts [start_s, start_s + duration_s]: ramps linearly from 0 to
/// peak over ramp_s, holds, and ramps back to 0 over the last ramp_s. ramp_s = 0 is a step:
/// peak on [start_s, start_s + duration_s), zero elsewhere. Needs 2 ramp_s <= duration_s.
struct GustConfig {
  double start_s = 0;
  double duration_s = 0;
  double ramp_s = 0;
  Eigen::Vector3d peak_mps = Eigen::Vector3d::Zero();
};

/// Immutable wind description (the scenario's `world.wind`).
struct WindConfig {
  Eigen::Vector3d mean_mps = Eigen::Vector3d::Zero();  // constant mean wind, world ENU
  std::vector<GustConfig> gusts;                       // summed when they overlap
  TurbulenceConfig turbulence;
};

/// A rule a WindConfig breaks: the key path under `wind` and what is wrong, for the parser
/// to turn into an InputError at the right line.
struct WindConfigProblem {
  std::string key;      // e.g. "gusts[1].ramp_s"
  std::string problem;  // e.g. "2 x ramp_s (6) exceeds duration_s (5)"
};

/// The first rule `config` breaks, or nothing: finite vectors; gusts with start_s >= 0,
/// duration_s > 0, ramp_s >= 0, 2 ramp_s <= duration_s; explicit sigmas >= 0 and scale
/// lengths > 0; min_airspeed_mps > 0.
std::optional<WindConfigProblem> findWindConfigProblem(const WindConfig& config);

/// Sum of the gusts at time t [s], world ENU [m/s]; a pure function of t.
Eigen::Vector3d gustVelocity_W(const std::vector<GustConfig>& gusts, double t_s);

/// Seed of the turbulence generator: splitmix64(scenario_seed ^ fnv1a64("wind.turbulence")).
uint64_t windTurbulenceSeed(uint64_t scenario_seed);

/// Rotation from the mean-wind axes T (u along the horizontal mean wind, v to its left,
/// w up) to world ENU; u is east when the horizontal mean wind is zero.
Eigen::Matrix3d meanWindAxes_R_WT(const Eigen::Vector3d& mean_mps);

/// What the last evaluation gave (for logs and tests).
struct WindState {
  int64_t tick = -1;                                         // -1 before the first call
  Eigen::Vector3d v_WA_W = Eigen::Vector3d::Zero();          // total air velocity, ENU
  Eigen::Vector3d gust_W = Eigen::Vector3d::Zero();          // gust part, ENU
  Eigen::Vector3d turbulence_T = Eigen::Vector3d::Zero();    // (u, v, w), mean-wind axes
  Eigen::Vector3d turbulence_W = Eigen::Vector3d::Zero();    // the same in ENU
  double altitude_m = 0;   // altitude used by the Dryden formulas (after clamping)
  double airspeed_mps = 0; // V used by the filters on the step into this tick (floored)
};

/// The wind component. Deterministic: the turbulence sequence depends only on the
/// scenario seed, dt, and the (altitude, airspeed) history, not on wall time.
class Wind {
 public:
  /// Throws std::invalid_argument("key: problem") if findWindConfigProblem reports one;
  /// dt_s > 0 is the physics step.
  Wind(const WindConfig& config, uint64_t scenario_seed, double dt_s);

  /// Air velocity at the vehicle at tick `tick` (t = tick * dt), world ENU [m/s]: mean +
  /// gusts(t) + turbulence. Call once per physics tick with non-decreasing ticks; calling
  /// again with the same tick returns the same value, and a skipped tick still advances the
  /// turbulence by one step each (so, at constant altitude and airspeed, the value at a tick
  /// does not depend on which ticks were asked for). A tick before the last throws
  /// std::logic_error. The first call's tick starts the turbulence in its stationary
  /// distribution.
  ///
  /// Altitude h = p_WB.z (height above the ground plane z = 0), clamped to [10, 1000] ft
  /// for the Dryden formulas. Airspeed V = |mean - v_WB_W|: the speed at which the vehicle
  /// crosses the turbulence frozen in the mean-moving air mass (Taylor's hypothesis), floored
  /// at turbulence.min_airspeed_mps (default 1 m/s) so that a vehicle hovering in calm air
  /// keeps a finite correlation time L / V. The gusts and the turbulence do not enter V
  /// (they would make V depend on the random output itself).
  Eigen::Vector3d velocity(int64_t tick, const Eigen::Vector3d& p_WB,
                           const Eigen::Vector3d& v_WB_W);
  /// Same, with the vehicle at rest over the ground: V = |mean wind|, floored.
  Eigen::Vector3d velocity(int64_t tick, const Eigen::Vector3d& p_WB) {
    return velocity(tick, p_WB, Eigen::Vector3d::Zero());
  }

  const WindConfig& config() const { return config_; }
  const WindState& state() const { return state_; }
  double dt_s() const { return dt_s_; }
  /// Mean-wind axes to ENU (fixed by the mean wind).
  const Eigen::Matrix3d& R_WT() const { return R_WT_; }

 private:
  WindConfig config_;
  double dt_s_;
  Eigen::Matrix3d R_WT_;
  std::optional<DrydenTurbulence> turbulence_;  // absent for kNone
  WindState state_;
};

}  // namespace quadsim
