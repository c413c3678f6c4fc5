// The `controller: {type: px4, ...}` block of a scenario: quadsim as the simulator PX4 SITL's
// simulator_mavlink module connects to (reference: /work/shared/reference/autopilots.md,
// "PX4 SITL"). Validated once, immutable afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/config/config_node.h"
#include "hil/link_config.h"

namespace quadsim {

// PX4's startup (px4-rc.mavlink) gives instances above 9 one shared offboard port (14549).
inline constexpr int kPx4MaxInstance = 9;
inline constexpr int kPx4Outputs = 16;  // HIL_ACTUATOR_CONTROLS.controls

struct Px4Config {
  int instance = 0;  // PX4's -i: simulator TCP port 4560 + instance
  // HIL_SENSOR rate: one lockstep exchange per message, so PX4's clock advances by exactly
  // 1/rate_hz per exchange. PX4's own simulators send 250 Hz. Must divide physics.rate_hz.
  double rate_hz = 250;
  // channels[i]: the 1-based PX4 output (HIL_ACTUATOR_CONTROLS.controls[channel - 1], PX4's
  // motor `channel`) that drives rotor i of the vehicle file. Default: PX4's quad-x order
  // (motor 1 front-right CCW, 2 back-left CCW, 3 front-left CW, 4 back-right CW), the order
  // of vehicles/iris.yaml.
  std::vector<int> channels = {1, 2, 3, 4};
  double timeout_s = 1.0;          // wall-clock wait for the answer to a HIL_SENSOR (Gazebo: 1 s)
  double startup_timeout_s = 60;   // wall-clock wait for PX4 to connect
  LinkFailsafe failsafe = LinkFailsafe::kHold;
  // The PX4 build quadsim starts itself ("" = none: PX4 is started by hand): a folder with
  // bin/px4 and etc/. The scenario's `firmware:`, else the environment's QUADSIM_PX4_DIR.
  std::string firmware;
  int autostart = 10016;            // PX4_SYS_AUTOSTART: the airframe (10016 = none_iris)
  std::string sim_model = "none_iris";  // PX4_SIM_MODEL

  // The ground-station link (autopilot/mavlink/gcs_session.h) on PX4's offboard/API port:
  // quadsim binds UDP 127.0.0.1:14540 + instance, PX4 sends there from 14580 + instance, so
  // a ground station can still use 14550. Sim time for a COMMAND_ACK before a command is
  // sent again, and how long a command PX4 is not ready for (arming before its preflight
  // checks pass) is retried.
  bool gcs = true;  // false: quadsim does not talk to PX4 (no timeline commands)
  double ack_timeout_s = 1.5;
  double ready_timeout_s = 120;
  // Parameters set over MAVLink once PX4 is heard (PARAM_SET, each checked by its echo), in
  // file order, before any timeline command.
  std::vector<std::pair<std::string, double>> params;

  uint16_t simulatorPort() const { return static_cast<uint16_t>(4560 + instance); }
  uint16_t gcsPort() const { return static_cast<uint16_t>(14540 + instance); }       // quadsim's
  uint16_t px4GcsPort() const { return static_cast<uint16_t>(14580 + instance); }    // PX4's
};

/// Parses the controller block (its `type` key is the caller's) for a vehicle of
/// `n_rotors` rotors. Throws InputError naming the key.
Px4Config parsePx4Config(const ConfigNode& controller, size_t n_rotors);

}  // namespace quadsim
