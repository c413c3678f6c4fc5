#include "autopilot/px4/px4_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "autopilot/common/gcs_commands.h"
#include "autopilot/px4/hil_messages.h"
#include "engine/core/errors.h"
#include "engine/core/format.h"

namespace quadsim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// HIL_GPS carries the receiver's UNIX time: a fixed epoch (2026-01-01T00:00:00Z) plus the
// simulation time, so that a run does not depend on the day it is flown.
constexpr uint64_t kGpsEpochUsec = 1767225600ULL * 1000000ULL;
constexpr uint8_t kArmedFlag = 0x80;  // HIL_ACTUATOR_CONTROLS.mode: MAV_MODE_FLAG_SAFETY_ARMED
constexpr double kAcceptSlice_s = 0.1;

}  // namespace

nlohmann::json Px4Counters::toJson() const {
  nlohmann::json j = link.toJson();
  j["protocol"] = "px4_simulator_mavlink";
  j["hil_sensor_sent"] = hil_sensor_sent;
  j["hil_gps_sent"] = hil_gps_sent;
  j["actuator_messages"] = actuator_messages;
  j["lockstep_answers"] = lockstep_answers;
  j["unpaired"] = unpaired;
  j["other_messages"] = other_messages;
  j["first_answer_t_s"] = first_answer_t_s;
  j["armed_t_s"] = armed_t_s;
  j["control_max"] = control_max;
  j["wait_wall_s"] = wait_wall_s;
  j["own_us_per_exchange"] = own_exchanges ? own_wall_s / static_cast<double>(own_exchanges) * 1e6 : 0.0;
  j["mavlink_frames"] = parser.frames;
  j["mavlink_garbage_bytes"] = parser.garbage_bytes;
  j["mavlink_bad_crc"] = parser.bad_crc;
  j["mavlink_unknown_msgid"] = parser.unknown_msgid;
  return j;
}

Px4Controller::Px4Controller(const Px4Config& config, const VehicleConfig& vehicle, double physics_rate_hz,
                             const std::string& run_dir, const GeodeticPoint& home)
    : config_(config), dt_s_(1.0 / physics_rate_hz), run_dir_(run_dir), enu_(home), command_(vehicle.rotors.size(), 0.0) {
  QUADSIM_DEMAND(config_.channels.size() == vehicle.rotors.size());
  server_ = std::make_unique<TcpServer>(config_.simulatorPort());
  if (config_.gcs) {
    gcs_socket_ = std::make_unique<UdpSocket>(HostPort{"127.0.0.1", config_.gcsPort()});
    gcs_socket_->setPeer(HostPort{"127.0.0.1", config_.px4GcsPort()});
    mavlink::GcsConfig g;
    g.firmware = mavlink::Firmware::kPx4;
    g.target_system = static_cast<uint8_t>(config_.instance + 1);  // PX4's rcS: MAV_SYS_ID = 1 + instance
    g.ack_timeout_s = config_.ack_timeout_s;
    g.ready_timeout_s = config_.ready_timeout_s;
    g.home_amsl_m = home.alt_m;
    gcs_ = std::make_unique<mavlink::GcsSession>(g);
    gcs_->requestMessage(mavlink::ExtendedSysState::kInfo.id, 2);
    for (const auto& [name, value] : config_.params) gcs_->setParam(name, static_cast<float>(value));
  }
  if (!config_.firmware.empty()) firmware_ = startPx4(config_, run_dir_);
}

nlohmann::json Px4Controller::toJson() const {
  nlohmann::json j = counters_.toJson();
  if (gcs_) j["gcs"] = gcsJson(*gcs_, "udp 127.0.0.1:" + std::to_string(config_.gcsPort()));
  return j;
}

void Px4Controller::command(int64_t /*tick*/, const Command& c, const Estimate& estimate) {
  if (!gcs_) {
    ++refused_here_;
    events_.push_back({"command_refused", "controller.gcs is false: quadsim does not talk to PX4"});
    return;
  }
  if (const std::string why = queueCommand(*gcs_, c, estimate, enu_, "PX4"); !why.empty()) {
    ++refused_here_;
    events_.push_back({"command_refused", why});
  }
}

// The ground-station link on the sim clock: what PX4 sent since the last exchange in, the
// session's heartbeat, commands and resends out.
void Px4Controller::pumpGcs() {
  if (!gcs_) return;
  const double t_s = static_cast<double>(tick_) * dt_s_;
  std::vector<uint8_t> msg;
  for (int i = 0; i < 256; ++i) {  // datagrams already there; never waits
    const Received r = gcs_socket_->receive(&msg, 0);
    if (r == Received::kNothing) break;
    if (r == Received::kMessage) gcs_->receive(msg, t_s);
  }
  gcs_->update(t_s);
  const std::vector<uint8_t> out = gcs_->takeOutput();
  if (!out.empty()) gcs_socket_->send(out.data(), out.size());
  for (mavlink::GcsEvent& e : gcs_->takeEvents()) events_.push_back({std::move(e.kind), std::move(e.detail)});
}

Px4Controller::~Px4Controller() = default;

void Px4Controller::observeSamples(int64_t /*tick*/, const SensorSamples& s) {
  samples_ = s;
  mag_fresh_ |= s.mag.fresh;
  baro_fresh_ |= s.baro.fresh;
  gps_fresh_ |= s.gps.fresh;
}

void Px4Controller::observeTruth(int64_t tick, const BodyState& /*truth*/, std::span<const double>) { tick_ = tick; }

// PX4's clock: this tick's time, shifted by one exchange so that the first is > 0 as PX4
// requires (strictly increasing after that).
uint64_t Px4Controller::timeUsec() const {
  return static_cast<uint64_t>(std::llround(static_cast<double>(tick_) * dt_s_ * 1e6 + 1e6 / config_.rate_hz));
}

// Waits for PX4 to connect; it retries its connection until the simulator listens.
void Px4Controller::connect() {
  const auto t0 = Clock::now();
  while (!server_->accept(kAcceptSlice_s)) {
    // In daemon mode PX4 stays up when its startup script fails: its console says so.
    if (firmware_ && !firmware_->exited() && firmware_->logContains("Startup script returned with return value"))
      firmware_->stop();
    if (firmware_ && firmware_->exited())
      throw RuntimeFailure("px4: " + firmware_->spec().argv[0] + " " + firmware_->status() +
                           " before it connected to tcp 127.0.0.1:" + std::to_string(config_.simulatorPort()) +
                           "; its last output (" + firmware_->spec().log_path + "):" + firmware_->lastOutput());
    if (secondsSince(t0) < config_.startup_timeout_s) continue;
    std::ostringstream t;
    t << "px4: no simulator connection on tcp 127.0.0.1:" << config_.simulatorPort() << " within "
      << formatNumber(config_.startup_timeout_s) << " s (startup_timeout_s)";
    if (firmware_) {
      t << "; quadsim started " << firmware_->spec().argv[0] << ", its last output:" << firmware_->lastOutput();
    } else {
      t << ": start PX4 SITL with PX4_SYS_AUTOSTART=" << config_.autostart << " PX4_SIM_MODEL=" << config_.sim_model
        << " px4 -d -i " << config_.instance << " PX4_DIR/etc, or set controller.firmware (or QUADSIM_PX4_DIR)";
    }
    throw RuntimeFailure(t.str());
  }
  events_.push_back({"autopilot_connected", "PX4 connected to the simulator port tcp 127.0.0.1:" +
                                                std::to_string(config_.simulatorPort())});
  pace_start_wall_ = Clock::now();
  pace_start_tick_ = tick_;
}

void Px4Controller::sendSensors() {
  if (answered_at_) {
    counters_.own_wall_s += secondsSince(*answered_at_);
    ++counters_.own_exchanges;
  }
  std::vector<uint8_t> out;
  const uint64_t t_us = timeUsec();
  if (gps_fresh_ && samples_.gps.tick >= 0) {
    mavlink::appendFrame(out, mavlink::FrameHeader{seq_++, 1, 1, 0, std::nullopt}, hilGps(kGpsEpochUsec + t_us, samples_.gps));
    ++counters_.hil_gps_sent;
  }
  mavlink::appendFrame(out, mavlink::FrameHeader{seq_++, 1, 1, 0, std::nullopt},
                       hilSensor(t_us, samples_, mag_fresh_ && samples_.mag.tick >= 0, baro_fresh_ && samples_.baro.tick >= 0));
  gps_fresh_ = mag_fresh_ = baro_fresh_ = false;
  server_->send(out);
  ++counters_.hil_sensor_sent;
  ++counters_.link.states_sent;
}

void Px4Controller::handleFrame(const mavlink::Frame& frame, uint64_t wanted, bool* answered) {
  const auto m = mavlink::decode<mavlink::HilActuatorControls>(frame);
  if (!m) {
    ++counters_.other_messages;
    return;
  }
  ++counters_.actuator_messages;
  if (lockstep_ && wanted != 0 && m->time_usec != wanted) {
    ++counters_.unpaired;  // an answer to an exchange already over (or a stray one)
    return;
  }
  last_answer_wall_ = Clock::now();
  if (!lockstep_) {
    lockstep_ = true;
    counters_.first_answer_t_s = static_cast<double>(tick_) * dt_s_;
    events_.push_back({"lockstep", "PX4's first HIL_ACTUATOR_CONTROLS: from now on each HIL_SENSOR waits for its answer"});
  }
  for (size_t i = 0; i < command_.size(); ++i) {
    const float u = m->controls[static_cast<size_t>(config_.channels[i] - 1)];
    if (!std::isfinite(u)) {
      ++counters_.link.nan;
      continue;  // keeps the last good value
    }
    command_[i] = std::clamp(static_cast<double>(u), 0.0, 1.0);
    counters_.control_max = std::max(counters_.control_max, u);
  }
  if ((m->mode & kArmedFlag) != 0 && counters_.armed_t_s < 0) {
    counters_.armed_t_s = static_cast<double>(tick_) * dt_s_;
    events_.push_back({"autopilot_outputs_armed", "PX4's actuator outputs are armed"});
  }
  ++counters_.link.commands_accepted;
  *answered = true;
}

bool Px4Controller::readFrames(double timeout_s, uint64_t wanted) {
  rx_.clear();
  if (server_->receive(&rx_, timeout_s) == 0) return false;
  parser_.feed(rx_);
  bool answered = false;
  mavlink::Frame frame;
  while (parser_.poll(frame)) handleFrame(frame, wanted, &answered);
  counters_.parser = parser_.counters();
  return answered;
}

bool Px4Controller::awaitAnswer(uint64_t wanted) {
  const auto t0 = Clock::now();
  while (!server_->peerClosed()) {
    const double left = config_.timeout_s - secondsSince(t0);
    if (left <= 0) return false;
    if (readFrames(left, wanted)) {
      answered_at_ = Clock::now();
      counters_.link.rtt_us.push_back(static_cast<float>(secondsSince(t0) * 1e6));
      ++counters_.lockstep_answers;
      return true;
    }
  }
  return false;
}

// PX4's startup script goes on in wall time after its lockstep began (it starts the ground-
// station link last): until that link is heard, the exchanges keep to about real time as
// well, so that a loaded machine does not fly through many seconds of sim time meanwhile.
bool Px4Controller::booting() const { return gcs_ && !gcs_->connected(); }

void Px4Controller::paceLockstep() { std::this_thread::sleep_until(paceTarget()); }

// Real time since PX4 connected: the wall-clock moment of this tick.
std::chrono::steady_clock::time_point Px4Controller::paceTarget() const {
  return pace_start_wall_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                static_cast<double>(tick_ - pace_start_tick_) * dt_s_));
}

// Before lockstep: about real time since PX4 connected, reading what PX4 sends meanwhile.
void Px4Controller::pace() {
  const auto target = paceTarget();
  do {
    const double left = std::chrono::duration<double>(target - Clock::now()).count();
    if (readFrames(std::max(left, 0.0), 0) || server_->peerClosed()) return;
  } while (Clock::now() < target);
}

void Px4Controller::applyFailsafe(const std::string& why) {
  ++counters_.link.failsafe_applied;
  if (config_.failsafe == LinkFailsafe::kCut) std::fill(command_.begin(), command_.end(), 0.0);
  if (!on_failsafe_)
    events_.push_back({"link_failsafe", why + ": failsafe " + (config_.failsafe == LinkFailsafe::kCut ? "cut" : "hold")});
  on_failsafe_ = true;
}

void Px4Controller::peerLost() {
  lost_ = true;
  ++counters_.link.peer_lost;
  std::string detail = "PX4 closed the simulator connection (it never reconnects); the rest of the run is on the failsafe";
  if (firmware_ && firmware_->exited()) detail += " (PX4 " + firmware_->status() + ")";
  events_.push_back({"peer_lost", detail});
}

void Px4Controller::giveUpSilent() {
  silent_ = true;
  ++counters_.link.peer_lost;
  events_.push_back({"peer_lost", "PX4 sent no HIL_ACTUATOR_CONTROLS for " + formatNumber(config_.startup_timeout_s) +
                                      " s (startup_timeout_s): the exchanges go on without waiting, on the failsafe, "
                                      "until it answers again"});
}

// Given up for lost: only what already arrived is read; any answer brings PX4 back.
void Px4Controller::pollWhileSilent() {
  ++counters_.link.lost_exchanges;
  if (readFrames(0, 0)) {
    silent_ = false;
    events_.push_back({"peer_recovered", "PX4 answers again"});
    return;
  }
  ++counters_.link.timeouts;
  if (server_->peerClosed()) peerLost();
  applyFailsafe("PX4 is given up for lost");
}

void Px4Controller::update(const Setpoint& /*setpoint*/, const Estimate& /*estimate*/, std::vector<double>* sigma) {
  if (!server_->connected() && !server_->peerClosed()) connect();
  ++counters_.link.exchanges;
  const uint64_t failsafe_before = counters_.link.failsafe_applied;
  if (lost_) {
    ++counters_.link.lost_exchanges;
    ++counters_.link.timeouts;
    applyFailsafe("PX4 is gone");
  } else {
    sendSensors();
    const auto wait_start = Clock::now();
    if (silent_) {
      pollWhileSilent();
    } else if (lockstep_) {
      answered_at_.reset();
      if (!awaitAnswer(timeUsec())) {
        ++counters_.link.timeouts;
        if (server_->peerClosed()) peerLost();
        applyFailsafe(lost_ ? "PX4 is gone"
                            : "no HIL_ACTUATOR_CONTROLS for time_usec " + std::to_string(timeUsec()) + " within " +
                                  formatNumber(config_.timeout_s) + " s (timeout_s)");
        if (!lost_ && secondsSince(last_answer_wall_) >= config_.startup_timeout_s) giveUpSilent();
      }
      if (booting()) {
        paceLockstep();
        answered_at_.reset();  // the pacing is not quadsim's own share
      }
    } else {
      pace();
      if (server_->peerClosed()) {
        peerLost();
        applyFailsafe("PX4 is gone");
      }
    }
    counters_.wait_wall_s += secondsSince(wait_start);
  }
  if (counters_.link.failsafe_applied == failsafe_before) on_failsafe_ = false;
  pumpGcs();
  sigma->assign(command_.begin(), command_.end());
}

void Px4Controller::finish() {
  if (gcs_) {
    if (const std::string p = pendingCommands(*gcs_, "PX4", "(its offboard link never sent a heartbeat)"); !p.empty())
      events_.push_back({"command_pending", p});
  }
  if (counters_.actuator_messages == 0)
    events_.push_back({"warning", "PX4 sent no HIL_ACTUATOR_CONTROLS: its motors never ran (see autopilot.log)"});
  if (firmware_) firmware_->stop();
}

std::vector<ControllerEvent> Px4Controller::takeEvents() {
  std::vector<ControllerEvent> out;
  out.swap(events_);
  return out;
}

std::optional<LinkTotals> Px4Controller::linkTotals() const {
  LinkTotals t{counters_.link.exchanges, counters_.link.failsafe_applied, counters_.link.timeouts};
  t.commands_refused = commandsRefused(gcs_.get(), refused_here_);
  return t;
}

}  // namespace quadsim
