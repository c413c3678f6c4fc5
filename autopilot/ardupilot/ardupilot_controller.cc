#include "autopilot/ardupilot/ardupilot_controller.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "autopilot/common/gcs_commands.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/core/format.h"

namespace quadsim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Datagrams refused in a row before the link says so (once).
constexpr uint64_t kRefusedToWarn = 5;

}  // namespace

nlohmann::json ArduPilotCounters::toJson() const {
  nlohmann::json j = link.toJson();
  j["protocol"] = "ardupilot_json";
  j["servo_packets"] = servo_packets;
  j["resends"] = resends;
  j["answers_sent"] = answers_sent;
  j["frame_rate_hz"] = frame_rate_hz;
  j["first_frame_count"] = first_frame_count;
  j["last_frame_count"] = last_frame_count;
  j["pwm_min_us"] = pwm_min_us;
  j["pwm_max_us"] = pwm_max_us;
  j["frames_unset"] = frames_unset;
  j["frames_above_idle"] = frames_above_idle;
  j["mavlink_bytes"] = mavlink_bytes;
  j["sitl_read_json"] = sitl_read_json;
  return j;
}

nlohmann::json ArduPilotController::toJson() const {
  nlohmann::json j = counters_.toJson();
  if (gcs_) j["gcs"] = gcsJson(*gcs_, "tcp 127.0.0.1:" + std::to_string(config_.mavlinkPort()));
  return j;
}

ArduPilotController::ArduPilotController(const ArduPilotConfig& config, const VehicleConfig& vehicle,
                                         double physics_rate_hz, const GeodeticPoint& home, double home_heading_deg)
    : config_(config), dt_s_(1.0 / physics_rate_hz), enu_(home), command_(vehicle.rotors.size(), 0.0) {
  QUADSIM_DEMAND(config_.channels.size() == vehicle.rotors.size());
  socket_ = std::make_unique<UdpSocket>(HostPort{"127.0.0.1", config_.physicsPort()});
  if (config_.gcs) {
    mavlink::GcsConfig g;
    g.firmware = mavlink::Firmware::kArduCopter;
    g.ack_timeout_s = config_.ack_timeout_s;
    g.ready_timeout_s = config_.ready_timeout_s;
    g.home_amsl_m = home.alt_m;
    g.ready_text = "ArduPilot Ready";
    gcs_ = std::make_unique<mavlink::GcsSession>(g);
    // The landed state (on the ground, in the air) is not streamed unless asked for.
    gcs_->requestMessage(mavlink::ExtendedSysState::kInfo.id, 2);
    // No RC flight-mode switch: SITL's RC input (all channels at their defaults) takes the
    // mode back to STABILIZE ~0.2 s after "ArduPilot Ready" otherwise, undoing the timeline's
    // `mode`. The scenario's params may set it again.
    gcs_->setParam("FLTMODE_CH", 0);
    for (const auto& [name, value] : config_.params) gcs_->setParam(name, static_cast<float>(value));
  }
  if (!config_.firmware.empty() || config_.gcs) {
    FirmwareLaunch l;
    l.binary = config_.firmware;
    l.instance = config_.instance;
    l.home = home;
    l.home_heading_deg = home_heading_deg;
    l.connect_timeout_s = config_.startup_timeout_s;
    l.speedup = config_.speedup;
    firmware_ = std::make_unique<FirmwareProcess>(l);
  }
}

ArduPilotController::~ArduPilotController() = default;

void ArduPilotController::command(int64_t /*tick*/, const Command& c, const Estimate& estimate) {
  using Kind = Command::Kind;
  if (!gcs_) {
    ++refused_here_;
    events_.push_back({"command_refused", "controller.gcs is false: quadsim does not talk to ArduPilot"});
    return;
  }
  // ArduCopter GUIDED did not honour a reposition's speed (nor DO_CHANGE_SPEED) in a try:
  // its own parameters set the speeds.
  if ((c.kind == Kind::kGoto || c.kind == Kind::kLand) && c.speed_mps > 0)
    events_.push_back({"warning", std::string(c.kind == Kind::kGoto ? "goto" : "land") +
                                      " speed_mps is not sent to ArduPilot: it flies at its own " +
                                      (c.kind == Kind::kGoto ? "WPNAV_SPEED" : "LAND_SPEED") +
                                      " (cm/s; set it with param)"});
  // Sticks come only from a joystick: the scenario reader refuses sticks entries.
  if (const std::string why = queueCommand(*gcs_, c, estimate, enu_, "ArduCopter"); !why.empty()) {
    ++refused_here_;
    events_.push_back({"command_refused", why});
  }
}

void ArduPilotController::pumpGcs() {
  if (!gcs_ || !firmware_) return;
  const double t_s = static_cast<double>(tick_) * dt_s_;
  rx_.clear();
  firmware_->receive(&rx_);
  if (!rx_.empty()) gcs_->receive(rx_, t_s);
  gcs_->update(t_s);
  const std::vector<uint8_t> out = gcs_->takeOutput();
  if (!out.empty() && !firmware_->send(out) && !warned_gcs_lost_) {
    warned_gcs_lost_ = true;
    events_.push_back({"warning", "ardupilot: the MAVLink connection on TCP " + std::to_string(config_.mavlinkPort()) +
                                      " is gone: commands no longer reach SITL"});
  }
  for (mavlink::GcsEvent& e : gcs_->takeEvents()) events_.push_back({std::move(e.kind), std::move(e.detail)});
}

void ArduPilotController::observeSamples(int64_t /*tick*/, const SensorSamples& s) {
  if (!s.imu.fresh) return;  // between IMU samples SITL gets the last one again
  gyro_B_radps_ = s.imu.gyro_B_radps;
  accel_B_mps2_ = s.imu.accel_B_mps2;
}

void ArduPilotController::observeTruth(int64_t tick, const BodyState& truth, std::span<const double>) {
  tick_ = tick;
  truth_ = truth;
}

// The state of this tick in ArduPilot's frames: IMU from the sensor model (its noise and
// faults), position, velocity and attitude from the truth (SITL makes GPS, baro, compass).
void ArduPilotController::sendAnswer() {
  JsonState s;
  s.timestamp_s = static_cast<double>(tick_) * dt_s_;
  s.gyro_FRD_radps = frdFromFlu(gyro_B_radps_);
  s.accel_FRD_mps2 = frdFromFlu(accel_B_mps2_);
  s.p_NED_m = nedFromEnu(truth_.p_WB);
  s.v_NED_mps = nedFromEnu(truth_.v_WB_W);
  s.q_NED_FRD = qNedFrdFromEnuFlu(truth_.q_WB);
  answer_ = formatJsonState(s);
  socket_->send(reinterpret_cast<const uint8_t*>(answer_.data()), answer_.size());
  ++counters_.answers_sent;
  ++counters_.link.states_sent;
}

bool ArduPilotController::refuse(uint64_t* counter, size_t bytes, const char* reason) {
  ++*counter;
  ++refused_in_a_row_;
  if (!warned_refused_ && refused_in_a_row_ >= kRefusedToWarn) {
    warned_refused_ = true;
    const std::string text = "ardupilot: " + std::to_string(refused_in_a_row_) + " datagrams in a row on udp 127.0.0.1:" +
                             std::to_string(config_.physicsPort()) + " are no servo packet (last: " +
                             std::to_string(bytes) + " bytes, " + reason + "; expected 40 or 72 bytes, magic " +
                             std::to_string(kServoMagic16) + " or " + std::to_string(kServoMagic32) + ")";
    std::fprintf(stderr, "quadsim: warning: %s\n", text.c_str());
    events_.push_back({"warning", text});
  }
  return false;
}

bool ArduPilotController::accept(const std::vector<uint8_t>& bytes) {
  ServoPacket p;
  switch (parseServoPacket(bytes, &p)) {
    case ServoParse::kOk: break;
    case ServoParse::kWrongSize: return refuse(&counters_.link.wrong_size, bytes.size(), "wrong_size");
    case ServoParse::kBadMagic: return refuse(&counters_.link.bad_magic, bytes.size(), "bad_magic");
  }
  refused_in_a_row_ = 0;
  if (p.frame_rate_hz != static_cast<uint16_t>(config_.rate_hz))
    throw RuntimeFailure("ardupilot: SITL steps at " + std::to_string(p.frame_rate_hz) +
                         " Hz (the frame_rate of its servo packets, parameter SIM_RATE_HZ) but controller.rate_hz is " +
                         formatNumber(config_.rate_hz) + " Hz: make them equal (and a divisor of physics.rate_hz)");
  socket_->answerLastSender();
  ++counters_.servo_packets;
  if (any_frame_ && p.frame_count == counters_.last_frame_count) {
    // SITL sent the frame again: it did not get the answer. Give it the same answer.
    ++counters_.resends;
    socket_->send(reinterpret_cast<const uint8_t*>(answer_.data()), answer_.size());
    ++counters_.answers_sent;
    return false;
  }
  if (!any_frame_) counters_.first_frame_count = p.frame_count;
  counters_.last_frame_count = p.frame_count;
  counters_.frame_rate_hz = p.frame_rate_hz;
  bool unset = false, above_idle = false;
  for (size_t i = 0; i < command_.size(); ++i) {
    // A channel beyond a 16-channel packet reads 0 µs: that rotor stays off.
    const auto ch = static_cast<size_t>(config_.channels[i] - 1);
    const uint16_t pwm = ch < p.pwm_us.size() ? p.pwm_us[ch] : 0;
    command_[i] = throttleFromPwm(pwm);
    counters_.pwm_min_us = counters_.pwm_min_us < 0 ? pwm : std::min<int>(counters_.pwm_min_us, pwm);
    counters_.pwm_max_us = std::max<int>(counters_.pwm_max_us, pwm);
    unset |= pwm == 0;
    above_idle |= pwm > 1000;
  }
  counters_.frames_unset += unset ? 1 : 0;
  counters_.frames_above_idle += above_idle ? 1 : 0;
  any_frame_ = true;
  ++counters_.link.commands_accepted;
  return true;
}

bool ArduPilotController::awaitFrame(double limit_s) {
  const auto t0 = Clock::now();
  std::vector<uint8_t> msg;
  while (true) {
    const double left = limit_s - secondsSince(t0);
    if (left <= 0) return false;
    const Received r = socket_->receive(&msg, left);
    if (r == Received::kNothing) continue;
    if (r == Received::kOversized) {
      refuse(&counters_.link.oversized, msg.size(), "oversized");
      continue;
    }
    if (accept(msg)) return true;
  }
}

void ArduPilotController::applyFailsafe(const std::string& why) {
  ++counters_.link.failsafe_applied;
  if (config_.failsafe == LinkFailsafe::kCut) std::fill(command_.begin(), command_.end(), 0.0);
  if (!on_failsafe_)
    events_.push_back({"link_failsafe", why + ": failsafe " + (config_.failsafe == LinkFailsafe::kCut ? "cut" : "hold")});
  on_failsafe_ = true;
}

void ArduPilotController::noFrame(bool first) {
  if (first) {
    std::ostringstream t;
    t << "ardupilot: no servo packet on udp 127.0.0.1:" << config_.physicsPort() << " within "
      << formatNumber(config_.startup_timeout_s) << " s (startup_timeout_s)";
    if (counters_.link.dropped() > 0) t << "; " << counters_.link.dropped() << " datagrams refused";
    t << ": is arducopter running with --model JSON:127.0.0.1 -I" << config_.instance
      << ", and has a MAVLink client connected to TCP " << config_.mavlinkPort() << "?";
    if (firmware_) t << " (quadsim started " << config_.firmware << "; its last output:" << firmware_->lastOutput() << ")";
    throw RuntimeFailure(t.str());
  }
  ++counters_.link.timeouts;
  applyFailsafe("no servo packet for frame " + std::to_string(counters_.link.exchanges) + " within " +
                formatNumber(config_.timeout_s) + " s");
  if (secondsSince(last_frame_wall_) < config_.startup_timeout_s) return;
  lost_ = true;
  ++counters_.link.peer_lost;
  lost_at_exchange_ = counters_.link.exchanges;
  events_.push_back({"peer_lost", "ArduPilot sent no servo packet for " + formatNumber(config_.startup_timeout_s) +
                                      " s (startup_timeout_s); the frames go on without waiting, on the failsafe"});
}

// Given up for lost: only what already arrived is read; a frame brings the peer back.
void ArduPilotController::pollWhileLost() {
  ++counters_.link.lost_exchanges;
  std::vector<uint8_t> msg;
  bool fresh = false;
  for (int i = 0; i < 1024 && !fresh; ++i) {
    const Received r = socket_->receive(&msg, 0);
    if (r == Received::kNothing) break;
    if (r == Received::kMessage) fresh = accept(msg);
  }
  if (!fresh) {
    ++counters_.link.timeouts;
    applyFailsafe("ArduPilot is given up for lost");
    return;
  }
  lost_ = false;
  last_frame_wall_ = Clock::now();
  owed_ = true;
  events_.push_back({"peer_recovered", "ArduPilot sends again, after " +
                                           std::to_string(counters_.link.exchanges - lost_at_exchange_) +
                                           " frames given up for lost"});
}

void ArduPilotController::update(const Setpoint& /*setpoint*/, const Estimate& /*estimate*/,
                                 std::vector<double>* sigma) {
  pumpGcs();
  if (firmware_) counters_.mavlink_bytes = firmware_->mavlinkBytes();
  ++counters_.link.exchanges;
  const uint64_t failsafe_before = counters_.link.failsafe_applied;
  // The frame received last time has run for one frame: its answer is this tick's state.
  if (owed_) sendAnswer();
  owed_ = false;
  if (lost_) {
    pollWhileLost();
  } else {
    const bool first = !any_frame_;
    if (awaitFrame(first ? config_.startup_timeout_s : config_.timeout_s)) {
      owed_ = true;
      last_frame_wall_ = Clock::now();
    } else {
      noFrame(first);
    }
  }
  if (counters_.link.failsafe_applied == failsafe_before) on_failsafe_ = false;
  sigma->assign(command_.begin(), command_.end());
}

void ArduPilotController::finish() {
  if (gcs_) {
    if (const std::string p = pendingCommands(*gcs_, "ArduPilot", "(it never said \"ArduPilot Ready\")"); !p.empty())
      events_.push_back({"command_pending", p});
  }
  if (!firmware_) return;
  firmware_->stop();
  counters_.sitl_read_json = firmware_->logContains("JSON received:");
}

std::vector<ControllerEvent> ArduPilotController::takeEvents() {
  std::vector<ControllerEvent> out;
  out.swap(events_);
  return out;
}

std::optional<LinkTotals> ArduPilotController::linkTotals() const {
  LinkTotals t{counters_.link.exchanges, counters_.link.failsafe_applied, counters_.link.timeouts};
  t.commands_refused = commandsRefused(gcs_.get(), refused_here_);
  return t;
}

}  // namespace quadsim
