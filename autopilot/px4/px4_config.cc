#include "autopilot/px4/px4_config.h"

#include <unistd.h>

#include <cstdlib>

#include "autopilot/common/gcs_commands.h"

namespace quadsim {
namespace {

// A PX4 build folder: bin/px4 and the etc/ its startup scripts are in. `prefix` starts the
// message ("" or what named the folder).
void checkPx4Dir(const std::string& dir, const ConfigNode& where, const std::string& prefix) {
  if (::access((dir + "/bin/px4").c_str(), X_OK) != 0)
    where.fail(prefix + "\"" + dir + "\" has no executable bin/px4 (expected a PX4 SITL build folder with bin/ and etc/)");
  if (::access((dir + "/etc/init.d-posix/rcS").c_str(), R_OK) != 0)
    where.fail(prefix + "\"" + dir + "\" has no etc/init.d-posix/rcS (PX4's startup script)");
}

}  // namespace

Px4Config parsePx4Config(const ConfigNode& c, size_t n_rotors) {
  Px4Config p;
  c.expectMap({"type", "estimator", "instance", "rate_hz", "channels", "timeout_s", "startup_timeout_s", "failsafe",
               "firmware", "autostart", "sim_model", "gcs", "ack_timeout_s", "ready_timeout_s", "params"});
  if (c.has("instance")) {
    const ConfigNode n = c.get("instance");
    p.instance = static_cast<int>(n.inRange(0, kPx4MaxInstance));
    if (static_cast<double>(p.instance) != n.asDouble()) n.fail("expected a whole number 0..9");
  }
  if (c.has("rate_hz")) p.rate_hz = c.get("rate_hz").inRange(50, 1000);
  if (c.has("channels")) {
    p.channels = parseChannelMap(c.get("channels"), n_rotors, kPx4Outputs, "PX4 output");
  } else if (n_rotors != p.channels.size()) {
    c.fail("the default channels [1, 2, 3, 4] are for a quad; this vehicle has " + std::to_string(n_rotors) +
           " rotors: give channels, one PX4 output per rotor");
  }
  if (c.has("timeout_s")) p.timeout_s = c.get("timeout_s").inRange(1e-3, 60);
  if (c.has("startup_timeout_s")) p.startup_timeout_s = c.get("startup_timeout_s").inRange(1e-3, 3600);
  if (c.has("failsafe")) p.failsafe = parseFailsafe(c.get("failsafe"));
  p.gcs = c.getBool("gcs", true);
  if (c.has("ack_timeout_s")) p.ack_timeout_s = c.get("ack_timeout_s").inRange(0.01, 60);
  if (c.has("ready_timeout_s")) p.ready_timeout_s = c.get("ready_timeout_s").inRange(0, 3600);
  if (c.has("params")) p.params = parseParams(c.get("params"), "PX4");
  if (c.has("autostart")) {
    const ConfigNode n = c.get("autostart");
    p.autostart = static_cast<int>(n.inRange(1, 9999999));
    if (static_cast<double>(p.autostart) != n.asDouble()) n.fail("expected a whole airframe number");
  }
  if (c.has("sim_model")) {
    p.sim_model = c.get("sim_model").asString();
    if (p.sim_model.empty() || p.sim_model.find_first_of(" \t\n/") != std::string::npos)
      c.get("sim_model").fail("expected a model name such as none_iris");
  }
  if (c.has("firmware")) {
    p.firmware = c.get("firmware").asString();
    checkPx4Dir(p.firmware, c.get("firmware"), "");
  } else if (const char* dir = std::getenv("QUADSIM_PX4_DIR"); dir != nullptr && *dir != '\0') {
    p.firmware = dir;
    checkPx4Dir(p.firmware, c, "QUADSIM_PX4_DIR is set but ");
  }
  return p;
}

}  // namespace quadsim
