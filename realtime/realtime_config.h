// The scenario keys of the real-time and interop features: `outputs:` and `pilot:`.
#pragma once

#include <optional>

#include "engine/config/config_node.h"
#include "realtime/flightgear_output.h"
#include "realtime/joystick.h"

namespace quadsim {

struct OutputsConfig {
  std::optional<FlightGearOutputConfig> flightgear;
};

/// `outputs: {flightgear: {peer: host:port, rate_hz: 30}}`; throws InputError naming the key.
OutputsConfig readOutputs(const ConfigNode& n, double physics_rate_hz);

/// `pilot: {axes: {throttle: 2, roll: 0, pitch: 1, yaw: 3}, deadband: 0.05, invert: [pitch]}`.
PilotConfig readPilot(const ConfigNode& n);

}  // namespace quadsim
