// The `sensors:` block of vehicle and scenario files: overrides of the sensor defaults
// (shared/reference/sensors.md). A scenario's block applies on top of the vehicle's.
#pragma once

#include "engine/config/config_node.h"
#include "engine/sensors/sensors.h"

namespace quadsim {

/// Applies the keys present in `node` to `config`; unknown keys and bad values are
/// InputErrors naming file, line and key. `noise: false` zeroes every noise figure
/// (white noise, bias walk, turn-on bias, baro drift): ideal sensors.
void readSensorOverrides(const ConfigNode& node, SensorsConfig* config);

}  // namespace quadsim
