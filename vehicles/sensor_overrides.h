// The `sensors:` block of vehicle and scenario files: overrides of the sensor defaults
// (shared/reference/sensors.md). A scenario's block applies on top of the vehicle's.
#pragma once

#include <optional>

#include "engine/config/config_node.h"
#include "engine/sensors/sensors.h"

namespace quadsim {

/// Longest GPS latency a file may give: 10 s. The receiver keeps one entry per physics tick
/// of it (a replay buffer), so the limit bounds that buffer.
inline constexpr double kMaxGpsLatency_s = 10;

/// Where the values of a SensorsConfig that must fit the physics rate were written (the
/// last `sensors:` block that set each; nullopt: the default). Only a scenario knows its
/// physics rate, so it checks them, and names the key that set a bad value.
struct SensorOrigins {
  std::optional<ConfigNode> imu_rate, baro_rate, mag_rate, gps_rate, gps_latency;
};

/// Applies the keys present in `node` to `config`; unknown keys and bad values are
/// InputErrors naming file, line and key. `noise: false` zeroes every noise figure
/// (white noise, bias walk, turn-on bias, baro drift): ideal sensors.
/// `origins`, when given, records the nodes of the rates and the GPS latency it sets.
void readSensorOverrides(const ConfigNode& node, SensorsConfig* config, SensorOrigins* origins = nullptr);

}  // namespace quadsim
