#include "engine/physics/wind.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "engine/core/errors.h"
#include "engine/core/format.h"
#include "engine/core/noise.h"

namespace quadsim {
namespace {

// FNV-1a, 64 bit (Fowler, Noll, Vo): a stable hash of a component name.
// "expected <expectation>, got <value>" (append, not operator+: GCC 12 -Wrestrict).
std::string expected(std::string_view expectation, double value) {
  std::string out = "expected ";
  out.append(expectation).append(", got ").append(formatNumber(value));
  return out;
}

std::string indexed(std::string_view list, size_t i, std::string_view field) {
  std::string key(list);
  key.append("[").append(std::to_string(i)).append("].").append(field);
  return key;
}

}  // namespace

std::optional<WindConfigProblem> findWindConfigProblem(const WindConfig& config) {
  if (!config.mean_mps.allFinite()) return WindConfigProblem{"mean_mps", "must be finite"};
  for (size_t i = 0; i < config.gusts.size(); ++i) {
    const GustConfig& g = config.gusts[i];
    if (!std::isfinite(g.start_s) || g.start_s < 0) {
      return WindConfigProblem{indexed("gusts", i, "start_s"),
                               expected("a finite value >= 0", g.start_s)};
    }
    if (!std::isfinite(g.duration_s) || g.duration_s <= 0) {
      return WindConfigProblem{indexed("gusts", i, "duration_s"),
                               expected("a finite value > 0", g.duration_s)};
    }
    if (!std::isfinite(g.ramp_s) || g.ramp_s < 0) {
      return WindConfigProblem{indexed("gusts", i, "ramp_s"),
                               expected("a finite value >= 0", g.ramp_s)};
    }
    if (2 * g.ramp_s > g.duration_s) {
      std::string problem = "2 x ramp_s (";
      problem.append(formatNumber(2 * g.ramp_s)).append(") exceeds duration_s (");
      problem.append(formatNumber(g.duration_s)).append(")");
      return WindConfigProblem{indexed("gusts", i, "ramp_s"), problem};
    }
    if (!g.peak_mps.allFinite()) {
      return WindConfigProblem{indexed("gusts", i, "peak_mps"), "must be finite"};
    }
  }
  const TurbulenceConfig& t = config.turbulence;
  if (!std::isfinite(t.min_airspeed_mps) || t.min_airspeed_mps <= 0) {
    return WindConfigProblem{"turbulence.min_airspeed_mps",
                             expected("a finite value > 0", t.min_airspeed_mps)};
  }
  if (t.kind == TurbulenceKind::kExplicit) {
    const std::pair<const char*, double> sigmas[] = {{"turbulence.sigma_u_mps", t.sigma_u_mps},
                                                     {"turbulence.sigma_v_mps", t.sigma_v_mps},
                                                     {"turbulence.sigma_w_mps", t.sigma_w_mps}};
    for (const auto& [key, value] : sigmas) {
      if (!std::isfinite(value) || value < 0) {
        return WindConfigProblem{key, expected("a finite value >= 0", value)};
      }
    }
    const std::pair<const char*, std::optional<double>> lengths[] = {
        {"turbulence.length_u_m", t.length_u_m},
        {"turbulence.length_v_m", t.length_v_m},
        {"turbulence.length_w_m", t.length_w_m}};
    for (const auto& [key, value] : lengths) {
      if (value && (!std::isfinite(*value) || *value <= 0)) {
        return WindConfigProblem{key, expected("a finite value > 0", *value)};
      }
    }
  }
  return std::nullopt;
}

Eigen::Vector3d gustVelocity_W(const std::vector<GustConfig>& gusts, double t_s) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const GustConfig& g : gusts) {
    const double end_s = g.start_s + g.duration_s;
    double shape = 0;
    if (g.ramp_s == 0) {
      shape = (t_s >= g.start_s && t_s < end_s) ? 1.0 : 0.0;
    } else if (t_s > g.start_s && t_s < end_s) {
      // Trapezoid: rising edge, falling edge, plateau at 1.
      shape = std::min({1.0, (t_s - g.start_s) / g.ramp_s, (end_s - t_s) / g.ramp_s});
    }
    if (shape != 0) sum += shape * g.peak_mps;
  }
  return sum;
}

uint64_t windTurbulenceSeed(uint64_t scenario_seed) {
  return componentSeed(scenario_seed, "wind.turbulence");
}

Eigen::Matrix3d meanWindAxes_R_WT(const Eigen::Vector3d& mean_mps) {
  const Eigen::Vector2d horizontal = mean_mps.head<2>();
  const double speed = horizontal.norm();
  // A horizontal mean below 1 um/s has no meaningful direction: u is east then.
  const Eigen::Vector2d dir = speed > 1e-6 ? Eigen::Vector2d(horizontal / speed)
                                           : Eigen::Vector2d(1.0, 0.0);
  Eigen::Matrix3d R;
  R.col(0) << dir.x(), dir.y(), 0;   // u: along the horizontal mean wind
  R.col(1) << -dir.y(), dir.x(), 0;  // v = w x u: to the left of the wind
  R.col(2) << 0, 0, 1;               // w: up
  return R;
}

Wind::Wind(const WindConfig& config, uint64_t scenario_seed, double dt_s)
    : config_(config), dt_s_(dt_s), R_WT_(meanWindAxes_R_WT(config.mean_mps)) {
  if (const auto problem = findWindConfigProblem(config)) {
    std::string message = "wind.";
    message.append(problem->key).append(": ").append(problem->problem);
    throw std::invalid_argument(message);
  }
  if (!(dt_s > 0) || !std::isfinite(dt_s)) {
    std::string message = "wind: dt_s: ";
    message.append(expected("a finite value > 0", dt_s));
    throw std::invalid_argument(message);
  }
  if (config.turbulence.kind != TurbulenceKind::kNone) {
    turbulence_.emplace(config.turbulence, windTurbulenceSeed(scenario_seed), dt_s);
  }
}

Eigen::Vector3d Wind::velocity(int64_t tick, const Eigen::Vector3d& p_WB,
                               const Eigen::Vector3d& v_WB_W) {
  QUADSIM_DEMAND(tick >= 0);
  QUADSIM_DEMAND(state_.tick < 0 || tick >= state_.tick);
  if (tick == state_.tick) return state_.v_WA_W;

  const double t_s = static_cast<double>(tick) * dt_s_;
  state_.gust_W = gustVelocity_W(config_.gusts, t_s);
  state_.altitude_m = std::clamp(p_WB.z(), kDrydenMinAltitude_m, kDrydenMaxAltitude_m);
  state_.airspeed_mps =
      std::max((config_.mean_mps - v_WB_W).norm(), config_.turbulence.min_airspeed_mps);

  if (turbulence_) {
    // The first call samples the stationary start; later calls advance once per tick.
    const int64_t steps = state_.tick < 0 ? 0 : tick - state_.tick;
    for (int64_t i = 0; i < steps; ++i) {
      turbulence_->advance(state_.altitude_m, state_.airspeed_mps);
    }
    state_.turbulence_T = turbulence_->output(state_.altitude_m);
    state_.turbulence_W = R_WT_ * state_.turbulence_T;
  }
  state_.tick = tick;
  state_.v_WA_W = config_.mean_mps + state_.gust_W;
  if (turbulence_) state_.v_WA_W += state_.turbulence_W;
  return state_.v_WA_W;
}

}  // namespace quadsim
