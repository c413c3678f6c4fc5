#include "realtime/realtime_config.h"

#include <cmath>
#include <sstream>

#include "engine/core/errors.h"

namespace quadsim {

OutputsConfig readOutputs(const ConfigNode& n, double physics_rate_hz) {
  n.expectMap({"flightgear"});
  OutputsConfig out;
  if (n.has("flightgear")) {
    const ConfigNode fg = n.get("flightgear");
    fg.expectMap({"peer", "rate_hz"});
    FlightGearOutputConfig c;
    c.where = fg.file() + ":" + std::to_string(fg.line());
    const ConfigNode peer = fg.require("peer");
    c.peer = peer.asString();
    std::string host;
    uint16_t port = 0;
    try {
      parseHostPort(c.peer, c.where, &host, &port);
    } catch (const InputError& e) {
      peer.fail(e.problem());
    }
    if (fg.has("rate_hz")) {
      const ConfigNode rate = fg.get("rate_hz");
      c.rate_hz = rate.positive();
      if (c.rate_hz > physics_rate_hz) {
        std::ostringstream msg;
        msg << "rate " << c.rate_hz << " Hz must be at most the physics rate " << physics_rate_hz << " Hz";
        rate.fail(msg.str());
      }
    }
    out.flightgear = c;
  }
  return out;
}

PilotConfig readPilot(const ConfigNode& n) {
  n.expectMap({"axes", "deadband", "invert"});
  PilotConfig c;
  if (n.has("axes")) {
    const ConfigNode axes = n.get("axes");
    axes.expectMap({"throttle", "roll", "pitch", "yaw"});
    auto read = [&](const char* name, int* axis) {
      if (!axes.has(name)) return;
      const ConfigNode a = axes.get(name);
      const long long v = a.asInt();
      if (v < 0 || v > 255) a.fail("expected an axis number 0..255, got " + std::to_string(v));
      *axis = static_cast<int>(v);
    };
    read("throttle", &c.throttle_axis);
    read("roll", &c.roll_axis);
    read("pitch", &c.pitch_axis);
    read("yaw", &c.yaw_axis);
  }
  if (n.has("deadband")) c.deadband = n.get("deadband").inRange(0, 0.5);
  if (n.has("invert")) {
    const ConfigNode inv = n.get("invert");
    for (size_t i = 0; i < inv.size(); ++i) {
      const std::string s = inv[i].asString();
      if (s == "throttle") {
        c.invert_throttle = true;
      } else if (s == "roll") {
        c.invert_roll = true;
      } else if (s == "pitch") {
        c.invert_pitch = true;
      } else if (s == "yaw") {
        c.invert_yaw = true;
      } else {
        inv[i].fail("expected throttle, roll, pitch or yaw, got \"" + s + "\"");
      }
    }
  }
  return c;
}

}  // namespace quadsim
