// The `controller: {type: ardupilot, ...}` block of a scenario: quadsim as ArduPilot SITL's
// JSON physics backend (/work/shared/reference/autopilots.md, "ArduPilot SITL"). Validated
// once, immutable afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/config/config_node.h"
#include "hil/link_config.h"

namespace quadsim {

inline constexpr int kArduPilotMaxInstance = 99;
inline constexpr int kArduPilotServoChannels = 32;  // the 72-byte packet's channel count

struct ArduPilotConfig {
  int instance = 0;  // SITL's -I: physics UDP port 9002 + 10 instance, MAVLink TCP 5760 + 10 instance
  // The servo frame rate (SITL's SIM_RATE_HZ, 1200 by default): one exchange per frame, so
  // the physics advances by exactly 1/rate_hz per answer. Must divide physics.rate_hz, and
  // must equal the frame_rate SITL puts in its packets (checked on the first one).
  double rate_hz = 1200;
  // channels[i]: the 1-based servo channel (SERVOn) that drives rotor i of the vehicle
  // file. Default: ArduPilot's X quad (M1 front-right CCW, M2 back-left CCW, M3 front-left
  // CW, M4 back-right CW) on a vehicle in PX4 quad-x order, like vehicles/iris.yaml.
  std::vector<int> channels = {1, 2, 3, 4};
  double timeout_s = 0.5;           // wall-clock wait for the next servo packet
  double startup_timeout_s = 30;    // wall-clock wait for the first (SITL boots first)
  LinkFailsafe failsafe = LinkFailsafe::kHold;
  // The arducopter binary quadsim starts itself ("" = none: someone else runs SITL). The
  // scenario's `firmware:`, else the environment's QUADSIM_ARDUPILOT_DIR/arducopter.
  std::string firmware;
  // SITL's --speedup when quadsim starts it: how many times real time SITL paces itself at.
  // Lockstep holds at any value (SITL waits for each answer); quadsim's physics sets the limit.
  double speedup = 1;
  // The ground-station link on TCP 5760 + 10 instance (autopilot/mavlink/gcs_session.h): sim
  // time for a COMMAND_ACK before a command is sent again, and how long a command SITL is
  // not ready for (arm before its EKF uses GPS, ~45 s after boot) is retried.
  bool gcs = true;  // false: quadsim does not connect (another client must, for SITL to boot)
  double ack_timeout_s = 1.5;
  double ready_timeout_s = 120;
  // Parameters set over MAVLink once SITL is heard (PARAM_SET, each checked by its echo),
  // in file order, before any timeline command.
  std::vector<std::pair<std::string, double>> params;

  uint16_t physicsPort() const { return static_cast<uint16_t>(9002 + 10 * instance); }
  uint16_t mavlinkPort() const { return static_cast<uint16_t>(5760 + 10 * instance); }
};

/// Parses the controller block (its `type` key is the caller's) for a vehicle of
/// `n_rotors` rotors. Throws InputError naming the key.
ArduPilotConfig parseArduPilotConfig(const ConfigNode& controller, size_t n_rotors);

}  // namespace quadsim
