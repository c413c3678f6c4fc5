// Motor fault models (DESIGN.md §4): what one active fault does to one rotor at a tick, as
// a RotorFaultEffect, and how several faults on a rotor compose. Formulas and the ramp
// ("magnitude fraction" f) are in fault_spec.h.
#pragma once

#include <cstdint>

#include "engine/physics/motor_fault_hook.h"
#include "engine/physics/vehicle_config.h"
#include "faults/fault_spec.h"

namespace quadsim {

/// A motor fault with its parameters resolved for a run: times in ticks, the stuck
/// throttle fixed, the rotor's healthy speed cap known.
struct MotorFaultParams {
  MotorFaultKind kind = MotorFaultKind::kOff;
  double effectiveness = 1;       // loss
  double stuck_sigma = 0;         // stuck: the command given, or the throttle at activation
  double healthy_omega_max_radps = 0;  // limit: the rotor's own cap
  double omega_max_radps = 0;     // limit target
  double tau_scale = 1;           // lag
  double sigma = 0;               // noise [throttle]
  int64_t period_ticks = 1;       // intermittent
  int64_t on_ticks = 1;           // intermittent: powered ticks at the start of each period
  double thrust_scale = 1;        // prop_damage
  double imbalance_N = 0;         // prop_damage
};

/// Resolves a motor spec. `current_sigma` is the throttle commanded at activation (used by
/// stuck without a command). period_ticks = max(1, round(period_s / dt)),
/// on_ticks = round(duty * period_s / dt).
MotorFaultParams resolveMotorFault(const FaultSpec& spec, const MotorConfig& motor, double dt_s,
                                   double current_sigma);

/// Magnitude fraction at `ticks_since_on` for a ramp of `ramp_ticks` (0: 1 at once):
/// min(1, ticks_since_on / ramp_ticks).
double rampFraction(int64_t ticks_since_on, int64_t ramp_ticks);

/// The effect of one active fault on its own: `sigma_in` is the throttle reaching it (the
/// command after the faults before it), `f` the magnitude fraction, `ticks_since_on` the
/// ticks since activation, `normal` one N(0, 1) draw (used by noise only). Healthy fields
/// stay at their defaults. sigma is not clamped here (composeMotorEffects does that).
RotorFaultEffect motorFaultEffect(const MotorFaultParams& p, double f, int64_t ticks_since_on,
                                  double sigma_in, double normal);

/// Composes `later` (computed with total->sigma as its input) into `total`: sigma taken from
/// `later` (the throttle passes through the faults in activation order), thrust, torque and
/// tau scales multiply, speed caps take the minimum, reversed is an or, imbalances add.
void composeMotorEffect(RotorFaultEffect* total, const RotorFaultEffect& later);

/// Clamps the composed throttle to [0, 1].
void finishMotorEffect(RotorFaultEffect* total);

}  // namespace quadsim
