#include "autopilot/mavlink/gcs_session.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace quadsim::mavlink {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ArduCopter/mode.h, enum class Mode::Number.
constexpr std::array<FlightMode, 26> kArduCopterModes{{
    {"STABILIZE", 0},  {"ACRO", 1},       {"ALT_HOLD", 2},      {"AUTO", 3},       {"GUIDED", 4},
    {"LOITER", 5},     {"RTL", 6},        {"CIRCLE", 7},        {"LAND", 9},       {"DRIFT", 11},
    {"SPORT", 13},     {"FLIP", 14},      {"AUTOTUNE", 15},     {"POSHOLD", 16},   {"BRAKE", 17},
    {"THROW", 18},     {"AVOID_ADSB", 19}, {"GUIDED_NOGPS", 20}, {"SMART_RTL", 21}, {"FLOWHOLD", 22},
    {"FOLLOW", 23},    {"ZIGZAG", 24},    {"SYSTEMID", 25},     {"AUTOROTATE", 26}, {"AUTO_RTL", 27},
    {"TURTLE", 28},
}};

// PX4 src/modules/commander/px4_custom_mode.h: custom_mode = main << 16 | sub << 24.
constexpr std::uint32_t px4(std::uint32_t main, std::uint32_t sub = 0) { return (main << 16) | (sub << 24); }
constexpr std::array<FlightMode, 13> kPx4Modes{{
    {"MANUAL", px4(1)},           {"ALTCTL", px4(2)},          {"POSCTL", px4(3)},
    {"AUTO.READY", px4(4, 1)},    {"AUTO.TAKEOFF", px4(4, 2)}, {"AUTO.LOITER", px4(4, 3)},
    {"AUTO.MISSION", px4(4, 4)},  {"AUTO.RTL", px4(4, 5)},     {"AUTO.LAND", px4(4, 6)},
    {"AUTO.PRECLAND", px4(4, 9)}, {"ACRO", px4(5)},            {"OFFBOARD", px4(6)},
    {"STABILIZED", px4(7)},
}};

std::string latLon(double lat_deg, double lon_deg) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.7f %.7f", lat_deg, lon_deg);  // 1e-7 deg: the wire's resolution
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.7g", v);
  return buf;
}

constexpr std::uint8_t kResultAccepted = 0, kResultTemporarilyRejected = 1,
                       kResultInProgress = 5;
constexpr std::uint8_t kMavTypeGcs = 6, kMavAutopilotInvalid = 8, kMavStateActive = 4;
constexpr std::uint8_t kModeFlagSafetyArmed = 0x80, kModeFlagCustomModeEnabled = 0x01;
constexpr std::uint8_t kParamTypeReal32 = 9;
constexpr std::uint8_t kFrameGlobalInt = 5, kFrameGlobalRelativeAltInt = 6;

const char* severityName(std::uint8_t s) {
  static constexpr const char* kNames[] = {"EMERGENCY", "ALERT",  "CRITICAL", "ERROR",
                                           "WARNING",   "NOTICE", "INFO",     "DEBUG"};
  return s < 8 ? kNames[s] : "SEVERITY?";
}

}  // namespace

std::span<const FlightMode> flightModes(Firmware firmware) {
  if (firmware == Firmware::kPx4) return kPx4Modes;
  return kArduCopterModes;
}

std::optional<std::uint32_t> customModeOf(Firmware firmware, std::string_view name) {
  for (const FlightMode& m : flightModes(firmware))
    if (m.name == name) return m.custom_mode;
  return std::nullopt;
}

std::string modeName(Firmware firmware, std::uint32_t custom_mode) {
  for (const FlightMode& m : flightModes(firmware))
    if (m.custom_mode == custom_mode) return std::string(m.name);
  return "custom mode " + std::to_string(custom_mode);
}

std::string modeNames(Firmware firmware) {
  std::string out;
  for (const FlightMode& m : flightModes(firmware)) out.append(out.empty() ? "" : ", ").append(m.name);
  return out;
}

std::string resultName(std::uint8_t result) {
  static constexpr const char* kNames[] = {"ACCEPTED",        "TEMPORARILY_REJECTED", "DENIED",
                                           "UNSUPPORTED",     "FAILED",               "IN_PROGRESS",
                                           "CANCELLED",       "COMMAND_LONG_ONLY",    "COMMAND_INT_ONLY",
                                           "COMMAND_UNSUPPORTED_MAV_FRAME"};
  return result < 10 ? kNames[result] : "RESULT_" + std::to_string(result);
}

std::string landedStateName(std::uint8_t state) {
  static constexpr const char* kNames[] = {"undefined", "on_ground", "in_air", "takeoff", "landing"};
  return state < 5 ? kNames[state] : "landed_state_" + std::to_string(state);
}

GcsSession::GcsSession(GcsConfig config) : config_(std::move(config)), ready_(config_.ready_text.empty()) {}

template <class M> void GcsSession::emit(const M& m) {
  FrameHeader h;
  h.seq = seq_++;
  h.sysid = config_.sysid;
  h.compid = config_.compid;
  const std::size_t before = out_.size();
  appendFrame(out_, h, m);
  counters_.bytes_out += out_.size() - before;
}

void GcsSession::event(std::string kind, std::string detail) { events_.push_back({std::move(kind), std::move(detail)}); }

std::vector<std::uint8_t> GcsSession::takeOutput() {
  std::vector<std::uint8_t> out;
  out.swap(out_);
  return out;
}

std::vector<GcsEvent> GcsSession::takeEvents() {
  std::vector<GcsEvent> out;
  out.swap(events_);
  return out;
}

std::vector<std::string> GcsSession::pending() const {
  std::vector<std::string> out;
  if (in_flight_) out.push_back(in_flight_->what);
  for (const Pending& p : queue_) out.push_back(p.what);
  return out;
}

// ------------------------------------------------------------------------------- commands

void GcsSession::queue(Pending p) {
  if (p.type == Pending::Type::kLong) {
    p.long_cmd.target_system = config_.target_system;
    p.long_cmd.target_component = config_.target_component;
  } else if (p.type == Pending::Type::kInt) {
    p.int_cmd.target_system = config_.target_system;
    p.int_cmd.target_component = config_.target_component;
  } else {
    p.param.target_system = config_.target_system;
    p.param.target_component = config_.target_component;
  }
  queue_.push_back(std::move(p));
}

void GcsSession::arm() {
  Pending p;
  p.what = "arm";
  p.long_cmd.command = kCmdComponentArmDisarm;
  p.long_cmd.param1 = 1;
  p.retry_when_failed = true;
  queue(std::move(p));
}

void GcsSession::disarm() {
  Pending p;
  p.what = "disarm";
  p.long_cmd.command = kCmdComponentArmDisarm;
  p.long_cmd.param1 = 0;
  queue(std::move(p));
}

void GcsSession::takeoff(double altitude_m) {
  Pending p;
  p.what = "takeoff " + num(altitude_m) + " m";
  p.long_cmd.command = kCmdNavTakeoff;
  if (config_.firmware == Firmware::kPx4) {
    p.long_cmd.param4 = p.long_cmd.param5 = p.long_cmd.param6 = kNaN;  // yaw, lat, lon: keep
    p.long_cmd.param7 = static_cast<float>(config_.home_amsl_m + altitude_m);
  } else {
    p.long_cmd.param7 = static_cast<float>(altitude_m);  // above home
  }
  queue(std::move(p));
}

void GcsSession::land() {
  if (config_.firmware == Firmware::kArduCopter) {
    setMode("LAND");
    return;
  }
  Pending p;
  p.what = "land";
  p.long_cmd.command = kCmdNavLand;
  p.long_cmd.param4 = p.long_cmd.param5 = p.long_cmd.param6 = p.long_cmd.param7 = kNaN;  // here
  queue(std::move(p));
}

void GcsSession::reposition(double lat_deg, double lon_deg, double alt_m, std::optional<double> yaw_deg) {
  Pending p;
  p.type = Pending::Type::kInt;
  p.what = "reposition " + latLon(lat_deg, lon_deg) + " at " + num(alt_m) + " m";
  CommandInt& c = p.int_cmd;
  c.command = kCmdDoReposition;
  c.param1 = -1;  // ground speed: the default
  c.param2 = 1;   // MAV_DO_REPOSITION_FLAGS_CHANGE_MODE
  c.param4 = yaw_deg ? static_cast<float>(*yaw_deg) : kNaN;
  c.x = static_cast<std::int32_t>(std::llround(lat_deg * 1e7));
  c.y = static_cast<std::int32_t>(std::llround(lon_deg * 1e7));
  if (config_.firmware == Firmware::kPx4) {
    c.frame = kFrameGlobalInt;
    c.z = static_cast<float>(config_.home_amsl_m + alt_m);
  } else {
    c.frame = kFrameGlobalRelativeAltInt;
    c.z = static_cast<float>(alt_m);
  }
  queue(std::move(p));
}

void GcsSession::hold(double lat_deg, double lon_deg, double alt_m) {
  if (config_.firmware == Firmware::kPx4) {
    setMode("AUTO.LOITER");
    return;
  }
  reposition(lat_deg, lon_deg, alt_m, std::nullopt);
  queue_.back().what = "hold at " + latLon(lat_deg, lon_deg) + " at " + num(alt_m) + " m";
}

bool GcsSession::setMode(std::string_view name) {
  const std::optional<std::uint32_t> mode = customModeOf(config_.firmware, name);
  if (!mode) return false;
  Pending p;
  p.what = "mode " + std::string(name);
  p.long_cmd.command = kCmdDoSetMode;
  p.long_cmd.param1 = kModeFlagCustomModeEnabled;
  if (config_.firmware == Firmware::kPx4) {
    p.long_cmd.param2 = static_cast<float>((*mode >> 16) & 0xFF);
    p.long_cmd.param3 = static_cast<float>((*mode >> 24) & 0xFF);
  } else {
    p.long_cmd.param2 = static_cast<float>(*mode);
  }
  queue(std::move(p));
  return true;
}

void GcsSession::setParam(std::string_view name, float value) {
  Pending p;
  p.type = Pending::Type::kParam;
  p.what = "param " + std::string(name) + " = " + num(value);
  p.param.param_id = paramId(name);
  p.param.param_value = value;
  p.param.param_type = kParamTypeReal32;
  queue(std::move(p));
}

void GcsSession::requestMessage(std::uint32_t msgid, double rate_hz) {
  Pending p;
  p.what = "stream message " + std::to_string(msgid) + " at " + num(rate_hz) + " Hz";
  p.long_cmd.command = kCmdSetMessageInterval;
  p.long_cmd.param1 = static_cast<float>(msgid);
  p.long_cmd.param2 = static_cast<float>(1e6 / rate_hz);  // interval, µs
  queue(std::move(p));
}

std::uint16_t GcsSession::commandOf(const Pending& p) const {
  return p.type == Pending::Type::kInt ? p.int_cmd.command : p.long_cmd.command;
}

void GcsSession::send(Pending& p, double t_s) {
  if (!p.started) {
    p.started = true;
    p.first_sent_s = t_s;
    ++counters_.commands;
    event("autopilot_command", p.what);
  } else {
    ++counters_.resends;
  }
  switch (p.type) {
    case Pending::Type::kLong: emit(p.long_cmd); break;
    case Pending::Type::kInt: emit(p.int_cmd); break;
    case Pending::Type::kParam: emit(p.param); break;
  }
  ++counters_.sends;
  ++p.sends;
  ++p.total_sends;
  p.last_sent_s = t_s;
  p.waiting_retry = false;
}

void GcsSession::finishInFlight() { in_flight_.reset(); }

void GcsSession::update(double t_s) {
  now_s_ = t_s;
  if (!last_heartbeat_s_ || t_s - *last_heartbeat_s_ >= config_.heartbeat_period_s - 1e-9) {
    Heartbeat hb;
    hb.type = kMavTypeGcs;
    hb.autopilot = kMavAutopilotInvalid;
    hb.system_status = kMavStateActive;
    emit(hb);
    ++counters_.heartbeats_sent;
    last_heartbeat_s_ = t_s;
  }
  if (!connected_ || !ready_) return;
  if (in_flight_) {
    Pending& p = *in_flight_;
    if (p.waiting_retry) {
      if (t_s - p.last_sent_s >= config_.retry_period_s - 1e-9) {
        p.sends = 0;
        send(p, t_s);
      }
    } else if (!p.in_progress && t_s - p.last_sent_s >= config_.ack_timeout_s - 1e-9) {
      if (p.sends > config_.retries) {
        ++counters_.timeouts;
        event("command_timeout", p.what + ": no answer to " + std::to_string(p.sends) + " sends, " +
                                     num(config_.ack_timeout_s) + " s apart" +
                                     (p.type == Pending::Type::kParam ? " (no PARAM_VALUE: is it a parameter of this firmware?)" : ""));
        finishInFlight();
      } else {
        send(p, t_s);
      }
    }
  }
  if (!in_flight_ && !queue_.empty()) {
    in_flight_ = std::move(queue_.front());
    queue_.pop_front();
    send(*in_flight_, t_s);
  }
}

// ------------------------------------------------------------------------------ receiving

void GcsSession::receive(std::span<const std::uint8_t> bytes, double t_s) {
  now_s_ = t_s;
  counters_.bytes_in += bytes.size();
  parser_.feed(bytes);
  Frame frame;
  while (parser_.poll(frame)) handle(frame, t_s);
}

void GcsSession::handle(const Frame& frame, double t_s) {
  if (frame.sysid != config_.target_system) {
    ++counters_.other_system_frames;
    return;
  }
  if (const auto hb = decode<Heartbeat>(frame)) {
    // Only the autopilot's own heartbeat (a camera or a GCS on the same system is not it).
    if (frame.compid != config_.target_component || hb->type == kMavTypeGcs || hb->autopilot == kMavAutopilotInvalid) {
      ++counters_.other_system_frames;
      return;
    }
    ++counters_.heartbeats_received;
    if (!connected_) {
      connected_ = true;
      event("autopilot_connected", std::string("system ") + std::to_string(frame.sysid) + " component " +
                                       std::to_string(frame.compid) + ", autopilot type " +
                                       std::to_string(hb->autopilot) + ", MAVLink " + std::to_string(frame.version));
    }
    const bool armed = (hb->base_mode & kModeFlagSafetyArmed) != 0;
    if (!mode_known_ || hb->custom_mode != custom_mode_) {
      custom_mode_ = hb->custom_mode;
      mode_known_ = true;
      event("autopilot_mode", modeName(config_.firmware, custom_mode_));
    }
    if (armed != armed_) {
      armed_ = armed;
      event(armed ? "autopilot_armed" : "autopilot_disarmed", "in " + modeName(config_.firmware, custom_mode_));
    }
    return;
  }
  if (frame.compid != config_.target_component) {
    ++counters_.other_system_frames;
    return;
  }
  if (const auto ack = decode<CommandAck>(frame)) return onAck(*ack, t_s);
  if (const auto pv = decode<ParamValue>(frame)) return onParamValue(*pv, t_s);
  if (const auto st = decode<StatusText>(frame)) {
    ++counters_.status_texts;
    const std::string text = statusText(*st);
    const auto last = text_reported_s_.find(text);
    if (last != text_reported_s_.end() && t_s - last->second < config_.text_repeat_s) {
      ++counters_.status_texts_repeated;
    } else {
      text_reported_s_[text] = t_s;
      event("autopilot_text", std::string(severityName(st->severity)) + ": " + text);
    }
    if (!ready_ && text.find(config_.ready_text) != std::string::npos) {
      ready_ = true;
      event("autopilot_ready", "\"" + config_.ready_text + "\": commands go from now on");
    }
    return;
  }
  if (const auto es = decode<ExtendedSysState>(frame)) {
    if (es->landed_state != landed_state_) {
      landed_state_ = es->landed_state;
      event("autopilot_landed_state", landedStateName(landed_state_));
    }
  }
}

void GcsSession::onAck(const CommandAck& ack, double t_s) {
  if (!in_flight_ || in_flight_->type == Pending::Type::kParam || ack.command != commandOf(*in_flight_)) {
    ++counters_.stray_acks;
    return;
  }
  // An ack addressed to another ground station is not ours (0 = unaddressed, a MAVLink 1 ack).
  if (ack.target_system != 0 && ack.target_system != config_.sysid) {
    ++counters_.stray_acks;
    return;
  }
  ++counters_.acks;
  Pending& p = *in_flight_;
  const std::string result = resultName(ack.result);
  if (ack.result == kResultAccepted) {
    ++counters_.accepted;
    event("command_ack", p.what + ": ACCEPTED" +
                             (p.total_sends > 1 ? " (sent " + std::to_string(p.total_sends) + " times over " +
                                                      num(t_s - p.first_sent_s) + " s)"
                                                : std::string()));
    finishInFlight();
    return;
  }
  if (ack.result == kResultInProgress) {
    if (!p.in_progress) event("command_ack", p.what + ": IN_PROGRESS");
    p.in_progress = true;
    return;
  }
  const auto& arm_not_ready = config_.arm_not_ready_results;
  const bool not_yet = ack.result == kResultTemporarilyRejected ||
                       (p.retry_when_failed &&
                        std::find(arm_not_ready.begin(), arm_not_ready.end(), ack.result) != arm_not_ready.end());
  if (not_yet && t_s - p.first_sent_s + config_.retry_period_s <= config_.ready_timeout_s + 1e-9) {
    // Only the first "not yet" is an event: the autopilot's STATUSTEXTs say why each time.
    if (!p.told_not_yet)
      event("command_ack", p.what + ": " + result + " (sent again every " + num(config_.retry_period_s) +
                               " s, for up to " + num(config_.ready_timeout_s) + " s)");
    p.told_not_yet = true;
    p.waiting_retry = true;
    p.in_progress = false;
    return;
  }
  ++counters_.refused;
  event("command_refused", p.what + ": " + result +
                               (not_yet ? " for " + num(t_s - p.first_sent_s) + " s (ready_timeout_s)" : std::string()));
  finishInFlight();
}

void GcsSession::onParamValue(const ParamValue& value, double /*t_s*/) {
  if (!in_flight_ || in_flight_->type != Pending::Type::kParam) return;  // a parameter list, not our echo
  Pending& p = *in_flight_;
  if (paramName(value.param_id) != paramName(p.param.param_id)) return;
  ++counters_.acks;
  const float want = p.param.param_value;
  if (value.param_value == want || std::abs(value.param_value - want) <= 1e-6f * std::max(1.0f, std::abs(want))) {
    ++counters_.accepted;
    event("param_set", paramName(value.param_id) + " = " + num(value.param_value));
  } else {
    ++counters_.refused;
    event("command_refused", p.what + ": the autopilot kept " + num(value.param_value));
  }
  finishInFlight();
}

}  // namespace quadsim::mavlink
