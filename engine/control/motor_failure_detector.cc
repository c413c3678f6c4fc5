#include "engine/control/motor_failure_detector.h"

#include <algorithm>
#include <cmath>

namespace quadsim {

MotorFailureDetector::MotorFailureDetector(const VehicleConfig& vehicle,
                                           const MotorFailureDetectorConfig& config)
    : config_(config) {
  for (const RotorConfig& r : vehicle.rotors) motors_.push_back(r.motor);
  suspect_s_.assign(motors_.size(), 0.0);
  failed_.assign(motors_.size(), false);
}

std::vector<size_t> MotorFailureDetector::update(double dt_s, const std::vector<double>& sigma,
                                                 const std::vector<double>& omega_radps) {
  std::vector<size_t> found;
  for (size_t i = 0; i < motors_.size() && i < sigma.size() && i < omega_radps.size(); ++i) {
    if (failed_[i]) continue;
    const MotorConfig& m = motors_[i];
    const double expected = std::clamp(m.cr_radps * sigma[i] + m.omega_b_radps, m.omega_min_radps,
                                       m.omega_max_radps);
    const bool suspect = sigma[i] >= config_.min_command && omega_radps[i] < config_.speed_ratio * expected;
    suspect_s_[i] = suspect ? suspect_s_[i] + dt_s : 0.0;
    if (suspect_s_[i] >= config_.confirm_s) {
      failed_[i] = true;
      found.push_back(i);
    }
  }
  return found;
}

}  // namespace quadsim
