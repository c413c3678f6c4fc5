// Where sensor faults act (STYLE.md 6: faults live where the signal is produced): a hook in
// the sensor pipeline. faults/ implements it; the simulation calls it right after sampling.
#pragma once

#include <cstdint>

#include "engine/sensors/sensors.h"

namespace quadsim {

/// Called once per physics tick after the sensors sample, before the estimator reads them.
class SensorFaultHook {
 public:
  virtual ~SensorFaultHook() = default;
  /// Alters the samples in place (a fresh sample may be dropped by clearing `fresh`).
  virtual void corruptSensors(int64_t tick, SensorSamples* samples) = 0;
};

}  // namespace quadsim
