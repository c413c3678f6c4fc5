// Motor-failure detection from ESC speed telemetry, as flight stacks do it: a motor whose
// measured speed stays far below what its throttle commands, for long enough, has failed.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/physics/vehicle_config.h"

namespace quadsim {

struct MotorFailureDetectorConfig {
  double min_command = 0.2;     // only judge a motor that is asked for real thrust
  double speed_ratio = 0.3;     // failed below this fraction of the commanded speed
  double confirm_s = 0.25;      // ... continuously for this long
};

class MotorFailureDetector {
 public:
  MotorFailureDetector(const VehicleConfig& vehicle, const MotorFailureDetectorConfig& config);
  /// Feeds one telemetry sample per motor (commanded throttle, measured speed) taken dt_s
  /// after the previous one; returns the channels newly found failed (each reported once).
  std::vector<size_t> update(double dt_s, const std::vector<double>& sigma,
                             const std::vector<double>& omega_radps);

 private:
  MotorFailureDetectorConfig config_;
  std::vector<MotorConfig> motors_;
  std::vector<double> suspect_s_;
  std::vector<bool> failed_;
};

}  // namespace quadsim
