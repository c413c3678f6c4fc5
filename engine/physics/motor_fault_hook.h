// Where motor faults act (STYLE.md 6: faults live where the signal is produced): a hook in
// the rotor pipeline. faults/ implements it; the physics only applies what it returns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

namespace quadsim {

/// How faults alter one rotor for the current tick. The default is a healthy rotor.
struct RotorFaultEffect {
  double sigma = 0;              // the throttle the motor actually gets (after off, stuck, noise, intermittent)
  double thrust_scale = 1;       // loss, prop_damage: thrust x this
  double torque_scale = 1;       // loss: reactive torque x this
  double omega_max_radps = std::numeric_limits<double>::infinity();  // limit: speed cap
  double tau_scale = 1;          // lag: both motor time constants x this
  bool reversed = false;         // the rotor turns the wrong way: thrust and torque flip sign
  double imbalance_N = 0;        // prop_damage: radial force turning with the rotor (1/rev)
};

/// Called once per physics tick for each rotor, before the motor advances.
class MotorFaultHook {
 public:
  virtual ~MotorFaultHook() = default;
  /// `commanded` is the controller's throttle in [0, 1]; returns the rotor's effect.
  virtual RotorFaultEffect motorEffect(size_t channel, int64_t tick, double commanded) = 0;
};

}  // namespace quadsim
