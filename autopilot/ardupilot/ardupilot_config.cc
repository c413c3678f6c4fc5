#include "autopilot/ardupilot/ardupilot_config.h"

#include "autopilot/common/gcs_commands.h"

#include <unistd.h>

#include <cstdlib>

namespace quadsim {

ArduPilotConfig parseArduPilotConfig(const ConfigNode& c, size_t n_rotors) {
  ArduPilotConfig a;
  c.expectMap({"type", "estimator", "instance", "rate_hz", "channels", "timeout_s", "startup_timeout_s",
               "failsafe", "firmware", "speedup", "gcs", "ack_timeout_s", "ready_timeout_s", "params"});
  if (c.has("instance")) {
    const ConfigNode n = c.get("instance");
    a.instance = static_cast<int>(n.inRange(0, kArduPilotMaxInstance));
    if (static_cast<double>(a.instance) != n.asDouble()) n.fail("expected a whole number 0..99");
  }
  if (c.has("rate_hz")) a.rate_hz = c.get("rate_hz").inRange(50, 10000);
  if (c.has("channels")) {
    a.channels = parseChannelMap(c.get("channels"), n_rotors, kArduPilotServoChannels, "servo channel");
  } else if (n_rotors != a.channels.size()) {
    c.fail("the default channels [1, 2, 3, 4] are for a quad; this vehicle has " + std::to_string(n_rotors) +
           " rotors: give channels, one servo channel per rotor");
  }
  if (c.has("timeout_s")) a.timeout_s = c.get("timeout_s").inRange(1e-3, 60);
  if (c.has("startup_timeout_s")) a.startup_timeout_s = c.get("startup_timeout_s").inRange(1e-3, 3600);
  if (c.has("failsafe")) a.failsafe = parseFailsafe(c.get("failsafe"));
  if (c.has("speedup")) a.speedup = c.get("speedup").inRange(0.1, 100);
  a.gcs = c.getBool("gcs", true);
  if (c.has("ack_timeout_s")) a.ack_timeout_s = c.get("ack_timeout_s").inRange(0.01, 60);
  if (c.has("ready_timeout_s")) a.ready_timeout_s = c.get("ready_timeout_s").inRange(0, 3600);
  if (c.has("params")) a.params = parseParams(c.get("params"), "ArduPilot");
  if (c.has("firmware")) {
    a.firmware = c.get("firmware").asString();
    if (::access(a.firmware.c_str(), X_OK) != 0)
      c.get("firmware").fail("\"" + a.firmware + "\" is not an executable file (the arducopter SITL binary)");
  } else if (const char* dir = std::getenv("QUADSIM_ARDUPILOT_DIR"); dir != nullptr && *dir != '\0') {
    a.firmware = std::string(dir) + "/arducopter";
    if (::access(a.firmware.c_str(), X_OK) != 0)
      c.fail("QUADSIM_ARDUPILOT_DIR is set but \"" + a.firmware + "\" is not an executable file");
  }
  return a;
}

}  // namespace quadsim
