#include "faults/motor_fault.h"

#include <algorithm>
#include <cmath>

namespace quadsim {

MotorFaultParams resolveMotorFault(const FaultSpec& spec, const MotorConfig& motor, double dt_s,
                                   double current_sigma) {
  MotorFaultParams p;
  p.kind = spec.motor_kind;
  p.effectiveness = spec.effectiveness;
  p.stuck_sigma = spec.has_command ? spec.command : current_sigma;
  p.healthy_omega_max_radps = motor.omega_max_radps;
  p.omega_max_radps = spec.omega_max_radps;
  p.tau_scale = spec.tau_scale;
  p.sigma = spec.sigma;
  if (spec.motor_kind == MotorFaultKind::kIntermittent) {
    p.period_ticks = std::max<int64_t>(1, std::llround(spec.period_s / dt_s));
    p.on_ticks = std::min(p.period_ticks, static_cast<int64_t>(std::llround(spec.duty * spec.period_s / dt_s)));
  }
  p.thrust_scale = spec.thrust_scale;
  p.imbalance_N = spec.imbalance_N;
  return p;
}

double rampFraction(int64_t ticks_since_on, int64_t ramp_ticks) {
  if (ramp_ticks <= 0 || ticks_since_on >= ramp_ticks) return 1.0;
  if (ticks_since_on <= 0) return 0.0;
  return static_cast<double>(ticks_since_on) / static_cast<double>(ramp_ticks);
}

RotorFaultEffect motorFaultEffect(const MotorFaultParams& p, double f, int64_t ticks_since_on,
                                  double sigma_in, double normal) {
  // healthy + f (target - healthy), field by field, written so both ends are exact.
  const auto lerp = [f](double healthy, double target) { return (1 - f) * healthy + f * target; };
  RotorFaultEffect e;
  e.sigma = sigma_in;
  switch (p.kind) {
    case MotorFaultKind::kOff:
      e.sigma = lerp(sigma_in, 0.0);
      break;
    case MotorFaultKind::kLoss:
      e.thrust_scale = e.torque_scale = lerp(1.0, p.effectiveness);
      break;
    case MotorFaultKind::kStuck:
      e.sigma = lerp(sigma_in, p.stuck_sigma);
      break;
    case MotorFaultKind::kLimit:
      e.omega_max_radps = lerp(p.healthy_omega_max_radps, p.omega_max_radps);
      break;
    case MotorFaultKind::kLag:
      e.tau_scale = lerp(1.0, p.tau_scale);
      break;
    case MotorFaultKind::kNoise:
      e.sigma = sigma_in + f * p.sigma * normal;
      break;
    case MotorFaultKind::kIntermittent: {
      // Powered for the first on_ticks of each period counted from activation.
      const bool powered = (ticks_since_on % p.period_ticks) < p.on_ticks;
      if (!powered) e.sigma = lerp(sigma_in, 0.0);
      break;
    }
    case MotorFaultKind::kPropDamage:
      e.thrust_scale = lerp(1.0, p.thrust_scale);
      e.imbalance_N = f * p.imbalance_N;
      break;
    case MotorFaultKind::kReversed:
      e.reversed = true;
      break;
  }
  return e;
}

void composeMotorEffect(RotorFaultEffect* total, const RotorFaultEffect& later) {
  total->sigma = later.sigma;
  total->thrust_scale *= later.thrust_scale;
  total->torque_scale *= later.torque_scale;
  total->omega_max_radps = std::min(total->omega_max_radps, later.omega_max_radps);
  total->tau_scale *= later.tau_scale;
  total->reversed = total->reversed || later.reversed;
  total->imbalance_N += later.imbalance_N;
}

void finishMotorEffect(RotorFaultEffect* total) { total->sigma = std::clamp(total->sigma, 0.0, 1.0); }

}  // namespace quadsim
