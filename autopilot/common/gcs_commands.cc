#include "autopilot/common/gcs_commands.h"

#include <cmath>
#include <optional>

#include "engine/core/euler.h"

namespace quadsim {

std::string queueCommand(mavlink::GcsSession& gcs, const Command& c, const Estimate& estimate,
                         const LocalEnuFrame& enu, const std::string& firmware_name) {
  using Kind = Command::Kind;
  switch (c.kind) {
    case Kind::kArm: gcs.arm(); return "";
    case Kind::kDisarm: gcs.disarm(); return "";
    case Kind::kTakeoff: gcs.takeoff(c.altitude_m); return "";
    case Kind::kLand: gcs.land(); return "";
    case Kind::kMode:
      if (!gcs.setMode(c.mode)) return "mode " + c.mode + ": not one of " + firmware_name + "'s modes";
      return "";
    case Kind::kParam:
      for (const auto& [name, value] : c.params) gcs.setParam(name, static_cast<float>(value));
      return "";
    case Kind::kHold: {
      const GeodeticPoint g = enu.geodeticFromEnu(estimate.p_WB);
      gcs.hold(g.lat_deg, g.lon_deg, estimate.p_WB.z());
      return "";
    }
    case Kind::kGoto: {
      const GeodeticPoint g = enu.geodeticFromEnu(c.position_m);
      std::optional<double> yaw_deg;  // ENU yaw (counter-clockwise from east) -> heading
      if (c.yaw_rad) yaw_deg = std::fmod(450.0 - radToDeg(*c.yaw_rad), 360.0);
      gcs.reposition(g.lat_deg, g.lon_deg, c.position_m.z(), yaw_deg);
      return "";
    }
    case Kind::kSticks: return "sticks: " + firmware_name + " takes no sticks from quadsim";
  }
  return "";
}

std::vector<std::pair<std::string, double>> parseParams(const ConfigNode& p, const std::string& firmware_name) {
  if (!p.isMap()) p.fail("expected {NAME: value, ...} (" + firmware_name + " parameters)");
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& name : p.keys()) {
    if (name.size() > 16) p.get(name).fail("a MAVLink parameter name has at most 16 characters");
    out.emplace_back(name, p.get(name).asDouble());
  }
  return out;
}

uint64_t commandsRefused(const mavlink::GcsSession* gcs, uint64_t refused_here) {
  return refused_here + (gcs ? gcs->counters().refused + gcs->counters().timeouts : 0);
}

std::string pendingCommands(const mavlink::GcsSession& gcs, const std::string& firmware_name,
                            const std::string& not_ready) {
  if (gcs.idle()) return "";
  std::string list;
  for (const std::string& p : gcs.pending()) list.append(list.empty() ? "" : ", ").append(p);
  return "the run ended before " + firmware_name + " answered: " + list + (gcs.ready() ? "" : " " + not_ready);
}

nlohmann::json gcsJson(const mavlink::GcsSession& gcs, const std::string& transport) {
  const mavlink::GcsCounters& g = gcs.counters();
  const mavlink::ParserCounters& p = gcs.parserCounters();
  return {{"transport", transport},
          {"connected", gcs.connected()},
          {"commands", g.commands},
          {"sends", g.sends},
          {"resends", g.resends},
          {"accepted", g.accepted},
          {"refused", g.refused},
          {"timeouts", g.timeouts},
          {"stray_acks", g.stray_acks},
          {"pending", gcs.pending()},
          {"heartbeats_sent", g.heartbeats_sent},
          {"heartbeats_received", g.heartbeats_received},
          {"status_texts", g.status_texts},
          {"status_texts_repeated", g.status_texts_repeated},
          {"armed_at_end", gcs.armed()},
          {"mode_at_end", gcs.mode()},
          {"landed_state_at_end", mavlink::landedStateName(gcs.landedState())},
          {"bytes_in", g.bytes_in},
          {"bytes_out", g.bytes_out},
          {"frames_in", p.frames},
          {"garbage_bytes", p.garbage_bytes},
          {"bad_crc", p.bad_crc},
          {"unknown_msgid", p.unknown_msgid}};
}

}  // namespace quadsim
