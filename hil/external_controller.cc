#include "hil/external_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/core/format.h"
#include "faults/fault_set.h"

namespace quadsim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr double kStartupResend_s = 0.25;  // while waiting for a first answer
constexpr int kMaxDrainedPerPeriod = 1024;  // stale messages read at the start of a period
// Datagrams refused in a row, none accepted in between, before the link says so: more than
// a corrupted answer or two, few enough to say it early in a start-up wait.
constexpr uint64_t kRefusedToWarn = 5;

}  // namespace

ExternalController::ExternalController(const LinkConfig& config, const VehicleConfig& vehicle,
                                       double physics_rate_hz)
    : ExternalController(config, vehicle, physics_rate_hz, openLinkTransport(config)) {}

ExternalController::ExternalController(const LinkConfig& config, const VehicleConfig& vehicle,
                                       double physics_rate_hz, std::unique_ptr<Transport> transport)
    : config_(config),
      n_motors_(vehicle.rotors.size()),
      dt_s_(1.0 / physics_rate_hz),
      dt_ns_(static_cast<uint32_t>(std::llround(1e9 / physics_rate_hz))),
      transport_(std::move(transport)),
      omega_radps_(n_motors_, 0.0),
      command_(n_motors_, 0.0) {
  if (n_motors_ < 1 || n_motors_ > QSHL_MAX_MOTORS)
    throw RuntimeFailure("the HIL protocols carry 1.." + std::to_string(QSHL_MAX_MOTORS) +
                         " motors; " + vehicle.name + " has " + std::to_string(n_motors_));
}

void ExternalController::observeSamples(int64_t tick, const SensorSamples& s) {
  auto f32 = [](double v) { return static_cast<float>(v); };
  if (s.imu.fresh) {
    qshl_imu m{};
    m.tick = static_cast<uint32_t>(tick);
    for (int i = 0; i < 3; ++i) {
      m.gyro_radps[i] = f32(s.imu.gyro_B_radps[i]);
      m.accel_mps2[i] = f32(s.imu.accel_B_mps2[i]);
    }
    // The scenario refuses a framed rate_hz this could happen at (scenarios/scenario.cc).
    if (imu_batch_.size() == QSHL_MAX_IMU) imu_batch_.erase(imu_batch_.begin());
    imu_batch_.push_back(m);
  }
  if (s.baro.fresh) {
    fresh_ |= QSHL_FRESH_BARO;
    state_.baro = {static_cast<uint32_t>(s.baro.tick), f32(s.baro.baro_alt_m), f32(s.baro.pressure_Pa)};
  }
  if (s.mag.fresh) {
    fresh_ |= QSHL_FRESH_MAG;
    state_.mag.tick = static_cast<uint32_t>(s.mag.tick);
    for (int i = 0; i < 3; ++i) state_.mag.field_gauss[i] = f32(s.mag.mag_B_gauss[i]);
  }
  if (s.gps.fresh) {
    fresh_ |= QSHL_FRESH_GPS;
    qshl_gps& g = state_.gps;
    g.tick = static_cast<uint32_t>(s.gps.tick);
    g.measured_tick = static_cast<uint32_t>(std::max<int64_t>(0, s.gps.measured_tick));
    g.lat_deg = s.gps.position.lat_deg;
    g.lon_deg = s.gps.position.lon_deg;
    g.alt_m = f32(s.gps.position.alt_m);
    for (int i = 0; i < 3; ++i) g.vel_ned_mps[i] = f32(s.gps.vel_NED_mps[i]);
    g.eph_m = f32(s.gps.eph_m);
    g.epv_m = f32(s.gps.epv_m);
    state_.gps_fix = s.gps.fix == GpsFix::k3d ? 3 : 0;  // the only fixes the GPS model has
  }
}

void ExternalController::observeTruth(int64_t tick, const BodyState& truth, std::span<const double> omega_radps) {
  tick_ = tick;
  truth_ = truth;
  for (size_t i = 0; i < n_motors_ && i < omega_radps.size(); ++i) omega_radps_[i] = omega_radps[i];
  armed_ = true;
}

void ExternalController::buildState(const Setpoint& sp) {
  const Eigen::Vector3d rpy = eulerFromQuat(truth_.q_WB);
  const double t_s = static_cast<double>(tick_) * dt_s_;
  out_.resize(QSHL_MAX_MESSAGE_BYTES);
  if (config_.protocol == LinkProtocol::kRaw || config_.protocol == LinkProtocol::kAscii) {
    const float raw[9] = {static_cast<float>(rpy[0]),          static_cast<float>(rpy[1]),
                          static_cast<float>(rpy[2]),          static_cast<float>(truth_.p_WB.x()),
                          static_cast<float>(truth_.p_WB.y()), static_cast<float>(truth_.p_WB.z()),
                          static_cast<float>(truth_.w_WB_B.x()), static_cast<float>(truth_.w_WB_B.y()),
                          static_cast<float>(truth_.w_WB_B.z())};
    if (config_.protocol == LinkProtocol::kRaw) {
      qshl_raw_pack_state(raw, out_.data());
      out_.resize(QSHL_RAW_STATE_BYTES);
    } else {
      const size_t n = qshl_ascii_format_state(reinterpret_cast<char*>(out_.data()), out_.size(), seq_, t_s, raw);
      out_.resize(n);
    }
    return;
  }
  qshl_state& s = state_;
  s.seq = seq_;
  s.tick = static_cast<uint32_t>(tick_);
  s.time_ns = static_cast<uint64_t>(tick_) * dt_ns_;
  s.dt_ns = dt_ns_;
  s.flags = armed_ ? QSHL_FLAG_ARMED : 0;
  s.n_motors = static_cast<uint8_t>(n_motors_);
  s.n_imu = static_cast<uint8_t>(imu_batch_.size());
  std::copy(imu_batch_.begin(), imu_batch_.end(), s.imu);
  s.fresh = fresh_;
  for (int i = 0; i < 3; ++i) {
    s.pos_m[i] = static_cast<float>(truth_.p_WB[i]);
    s.vel_mps[i] = static_cast<float>(truth_.v_WB_W[i]);
    s.rates_radps[i] = static_cast<float>(truth_.w_WB_B[i]);
    s.sp_pos_m[i] = static_cast<float>(sp.p_W[i]);
    s.sp_vel_ff_mps[i] = static_cast<float>(sp.v_ff_W[i]);
  }
  s.quat_wxyz[0] = static_cast<float>(truth_.q_WB.w());
  s.quat_wxyz[1] = static_cast<float>(truth_.q_WB.x());
  s.quat_wxyz[2] = static_cast<float>(truth_.q_WB.y());
  s.quat_wxyz[3] = static_cast<float>(truth_.q_WB.z());
  s.sp_mode = sp.mode == Setpoint::Mode::kPosition ? QSHL_SP_POSITION
              : sp.mode == Setpoint::Mode::kAttitude ? QSHL_SP_ATTITUDE : QSHL_SP_IDLE;
  s.sp_climb_rate_mode = sp.climb_rate_mode ? 1 : 0;
  s.sp_yaw_rad = static_cast<float>(sp.yaw_rad);
  s.sp_roll_rad = static_cast<float>(sp.roll_rad);
  s.sp_pitch_rad = static_cast<float>(sp.pitch_rad);
  s.sp_climb_rate_mps = static_cast<float>(sp.climb_rate_mps);
  s.sp_speed_limit_mps = static_cast<float>(sp.speed_limit_mps);
  for (size_t i = 0; i < n_motors_; ++i) s.omega_radps[i] = static_cast<float>(omega_radps_[i]);
  out_.resize(qshl_pack_state(&s, out_.data(), out_.size()));
  imu_batch_.clear();
  fresh_ = 0;
}

void ExternalController::sendState() {
  transport_->send(out_.data(), out_.size());
  ++counters_.states_sent;
}

bool ExternalController::answersCurrent(const std::vector<uint8_t>& b) const {
  if (!waiting_) return false;
  switch (config_.protocol) {
    case LinkProtocol::kRaw:
      return b.size() == 4 * n_motors_;  // raw has no sequence: the next answer is the one
    case LinkProtocol::kFramed: {
      qshl_command c;
      return qshl_parse_command(b.data(), b.size(), &c) == QSHL_OK && c.seq == seq_;
    }
    case LinkProtocol::kAscii: {
      double f[QSHL_MAX_MOTORS];
      uint32_t seq = 0;
      return qshl_ascii_parse_seq(reinterpret_cast<const char*>(b.data()), b.size(), "CMD", &seq, f,
                                  static_cast<unsigned>(n_motors_)) == QSHL_OK &&
             seq == seq_;
    }
  }
  return false;
}

bool ExternalController::accept(const std::vector<uint8_t>& b) {
  ++received_since_accept_;
  float sigma[QSHL_MAX_MOTORS] = {};
  uint32_t seq = seq_;
  bool has_seq = true;
  int r = QSHL_OK;
  if (config_.protocol == LinkProtocol::kRaw) {
    r = qshl_raw_parse_command(b.data(), b.size(), static_cast<unsigned>(n_motors_), sigma);
    if (r == QSHL_ERR_TRUNCATED || r == QSHL_ERR_OVERSIZED) r = -1;  // raw: wrong size
    has_seq = false;
  } else if (config_.protocol == LinkProtocol::kFramed) {
    qshl_command c;
    r = qshl_parse_command(b.data(), b.size(), &c);
    if (r == QSHL_OK && c.n_motors != n_motors_) r = QSHL_ERR_COUNT;
    seq = c.seq;
    std::copy(c.sigma, c.sigma + QSHL_MAX_MOTORS, sigma);
  } else {
    // A sequence field that is not a plain unsigned 32-bit integer (-5, 1.5, 4294967296)
    // is QSHL_ERR_COUNT, like any other malformed field: bad_count.
    double f[QSHL_MAX_MOTORS] = {};
    r = qshl_ascii_parse_seq(reinterpret_cast<const char*>(b.data()), b.size(), "CMD", &seq, f,
                             static_cast<unsigned>(n_motors_));
    if (r == QSHL_OK) {
      for (size_t i = 0; i < n_motors_; ++i) {
        sigma[i] = static_cast<float>(f[i]);
        if (r == QSHL_OK && !std::isfinite(f[i])) r = QSHL_ERR_NAN;
        if (r == QSHL_OK && (f[i] < 0 || f[i] > 1)) r = QSHL_ERR_RANGE;
      }
    }
  }
  switch (r) {
    case QSHL_OK: break;
    case -1: return refuse(&counters_.wrong_size, b.size(), "wrong_size");
    case QSHL_ERR_TRUNCATED: return refuse(&counters_.truncated, b.size(), "truncated");
    case QSHL_ERR_OVERSIZED: return refuse(&counters_.oversized, b.size(), "oversized");
    case QSHL_ERR_MAGIC: return refuse(&counters_.bad_magic, b.size(), "bad_magic");
    case QSHL_ERR_VERSION: return refuse(&counters_.bad_version, b.size(), "bad_version");
    case QSHL_ERR_CRC: return refuse(&counters_.bad_crc, b.size(), "bad_crc");
    case QSHL_ERR_TYPE: return refuse(&counters_.bad_type, b.size(), "bad_type");
    case QSHL_ERR_NAN: return refuse(&counters_.nan, b.size(), "nan");
    case QSHL_ERR_RANGE: return refuse(&counters_.out_of_range, b.size(), "out_of_range");
    default: return refuse(&counters_.bad_count, b.size(), "bad_count");
  }
  // Sequence: exactly the state being answered (lockstep), or newer than the last accepted.
  if (!has_seq) {
    if (config_.lockstep && !waiting_) {
      ++counters_.late;
      return false;
    }
  } else {
    switch (sequence_.check(seq, seq_, config_.lockstep, waiting_)) {
      case SeqVerdict::kAccept: break;
      case SeqVerdict::kDuplicate: ++counters_.duplicate; return false;
      case SeqVerdict::kLate: ++counters_.late; return false;
      case SeqVerdict::kReordered: ++counters_.reordered; return false;
    }
    sequence_.accept(seq);
  }
  for (size_t i = 0; i < n_motors_; ++i) command_[i] = sigma[i];
  any_accepted_ = true;
  ++counters_.commands_accepted;
  received_since_accept_ = refused_since_accept_ = 0;
  return true;
}

bool ExternalController::refuse(uint64_t* counter, size_t bytes, const char* reason) {
  ++*counter;
  if (corrupted_) return false;
  ++refused_since_accept_;
  refused_bytes_ = bytes;
  refused_reason_ = reason;
  if (!warned_refused_ && refused_since_accept_ >= kRefusedToWarn && refused_since_accept_ == received_since_accept_) {
    // Said as it happens (a start-up wait may go on for startup_timeout_s), and once.
    warned_refused_ = true;
    const std::string text = refusedText();
    std::fprintf(stderr, "quadsim: warning: %s\n", text.c_str());
    events_.push_back({"warning", text});
  }
  return false;
}

std::string ExternalController::refusedText() const {
  const size_t raw_bytes = 4 * n_motors_;
  const size_t framed_bytes = qshl_command_bytes(static_cast<unsigned>(n_motors_));
  std::ostringstream t;
  t << "peer " << transport_->peerName() << " answers, but " << refused_since_accept_ << " of "
    << received_since_accept_ << " datagrams refused: " << refused_bytes_ << " bytes";
  if (config_.protocol == LinkProtocol::kRaw) t << ", expected " << raw_bytes;
  if (config_.protocol == LinkProtocol::kFramed) t << ", expected " << framed_bytes;
  t << " (" << refused_reason_ << ")";
  if (config_.protocol == LinkProtocol::kFramed && refused_bytes_ == raw_bytes) t << ": is the peer speaking raw?";
  if (config_.protocol == LinkProtocol::kRaw && refused_bytes_ == framed_bytes) t << ": is the peer speaking framed?";
  return t.str();
}

uint64_t ExternalController::faultKey(const std::vector<uint8_t>& b) {
  // Which packet of the run this is, from what a lockstep run does not leave to the wall
  // clock: framed and ASCII, the seq it carries (the state it answers), wherever it
  // arrives; raw, the exchange it arrives in. Copies of one id count up in arrival order.
  uint32_t id = seq_;
  if (config_.protocol == LinkProtocol::kFramed && b.size() >= 12) {
    const uint8_t* p = b.data() + 8;
    id = qshl_get_u32(&p);
  } else if (config_.protocol == LinkProtocol::kAscii) {
    uint32_t seq = 0;
    double f[QSHL_MAX_MOTORS];
    if (qshl_ascii_parse_seq(reinterpret_cast<const char*>(b.data()), b.size(), "CMD", &seq, f,
                             static_cast<unsigned>(n_motors_)) == QSHL_OK)
      id = seq;
  }
  if (fault_key_copies_ > 0 && id == fault_key_id_) {
    ++fault_key_copies_;
  } else {
    fault_key_id_ = id;
    fault_key_copies_ = 1;
  }
  return (static_cast<uint64_t>(id) << 16) | std::min<uint64_t>(fault_key_copies_ - 1, 0xFFFF);
}

bool ExternalController::handle(std::vector<uint8_t> bytes, bool injected) {
  if (faults_ != nullptr && !injected) {
    const PacketDecision d = faults_->decidePacket(tick_, bytes.size(), faultKey(bytes));
    if (d.drop) {
      ++counters_.injected_loss;
      if (answersCurrent(bytes)) waiting_ = false;  // this exchange's answer is gone
      return false;
    }
    if (d.delay_ticks > 0) {
      ++counters_.injected_delay;
      if (answersCurrent(bytes)) waiting_ = false;  // it will arrive after its exchange
      delayed_.push_back({tick_ + d.delay_ticks, bytes});
      return false;
    }
    if (d.corrupt) {
      ++counters_.injected_corrupt;
      const bool was_answer = answersCurrent(bytes);
      applyCorruption(d, &bytes);
      if (d.duplicate) {
        ++counters_.injected_duplicate;
        injected_copies_.push_back(bytes);
      }
      corrupted_ = true;  // a refusal of it is the scenario's doing, not the peer's
      const bool ok = accept(bytes);
      corrupted_ = false;
      if (was_answer && !ok) waiting_ = false;  // the answer arrived, unreadable
      return ok;
    }
    if (d.duplicate) {
      ++counters_.injected_duplicate;
      injected_copies_.push_back(bytes);
    }
  }
  return accept(bytes);
}

void ExternalController::drainStale() {
  std::vector<uint8_t> msg;
  while (!injected_copies_.empty()) {
    std::vector<uint8_t> b = std::move(injected_copies_.front());
    injected_copies_.pop_front();
    handle(std::move(b), true);
  }
  while (!delayed_.empty() && delayed_.front().release_tick <= tick_) {
    std::vector<uint8_t> b = std::move(delayed_.front().bytes);
    delayed_.pop_front();
    handle(std::move(b), true);
  }
  // Bounded: a peer flooding the link cannot hold the simulation here; the rest waits
  // for the next period.
  for (int i = 0; i < kMaxDrainedPerPeriod; ++i) {
    const Received r = transport_->receive(&msg, 0);
    if (r == Received::kNothing) break;
    if (r == Received::kOversized) {
      ++received_since_accept_;
      refuse(&counters_.oversized, msg.size(), "oversized");
      continue;
    }
    handle(msg, false);
  }
}

std::string ExternalController::failsafeName() const {
  return config_.failsafe == LinkFailsafe::kCut ? "cut" : "hold";
}

void ExternalController::applyFailsafe(const std::string& why) {
  ++counters_.failsafe_applied;
  if (config_.failsafe == LinkFailsafe::kCut) std::fill(command_.begin(), command_.end(), 0.0);
  if (!on_failsafe_) events_.push_back({"link_failsafe", why + ": failsafe " + failsafeName()});
  on_failsafe_ = true;
}

// Lockstep (or the first answer of a free-running link): waits for the answer to state
// seq_, sent at `sent_at`; without one, the failsafe, and after startup_timeout_s of
// silence the peer is given up for lost. No first answer at all: RuntimeFailure.
void ExternalController::awaitAnswer(Clock::time_point sent_at) {
  const bool first = !any_accepted_;
  waiting_ = true;
  const double limit_s = first ? config_.startup_timeout_s : config_.timeout_s;
  std::vector<uint8_t> msg;
  auto last_send = sent_at;
  bool answered = false;
  while (waiting_) {
    const double left = limit_s - secondsSince(sent_at);
    if (left <= 0) break;
    // Until the peer has answered once, resend: it may have started after us.
    const double wait = first ? std::min(left, kStartupResend_s) : left;
    const Received r = transport_->receive(&msg, wait);
    if (r == Received::kOversized) {
      ++received_since_accept_;
      refuse(&counters_.oversized, msg.size(), "oversized");
      continue;
    }
    if (r == Received::kNothing) {
      if (first && secondsSince(last_send) >= kStartupResend_s) {
        sendState();
        last_send = Clock::now();
      }
      continue;
    }
    if (handle(msg, false)) {
      answered = true;
      waiting_ = false;
    }
  }
  // The answer arrived but a link fault removed it (waiting_ cleared without answering).
  const bool removed_by_fault = !answered && !waiting_;
  waiting_ = false;
  if (answered) {
    counters_.rtt_us.push_back(static_cast<float>(secondsSince(sent_at) * 1e6));
    last_answer_wall_ = Clock::now();
    return;
  }
  noAnswer(first, removed_by_fault, limit_s);
}

void ExternalController::noAnswer(bool first, bool removed_by_fault, double limit_s) {
  if (first && !removed_by_fault) {
    std::ostringstream text;
    const bool all_refused = refused_since_accept_ > 0 && refused_since_accept_ == received_since_accept_;
    if (all_refused) {
      text << "HIL " << refusedText() << " (no answer accepted within " << config_.startup_timeout_s << " s; ";
    } else {
      text << "HIL peer " << transport_->peerName() << " never answered within " << config_.startup_timeout_s
           << " s (";
    }
    text << counters_.states_sent << " " << toString(config_.protocol) << " states sent)";
    throw RuntimeFailure(text.str());
  }
  ++counters_.timeouts;
  applyFailsafe(removed_by_fault ? "the answer to state " + std::to_string(seq_) + " was removed by a link fault"
                                 : "no answer to state " + std::to_string(seq_) + " within " +
                                       formatNumber(limit_s) + " s");
  if (removed_by_fault) {
    last_answer_wall_ = Clock::now();  // the peer did answer; a link fault removed it
  } else if (config_.lockstep && secondsSince(last_answer_wall_) >= config_.startup_timeout_s) {
    // Answered before, silent since for startup_timeout_s: given up for lost (counted,
    // never fatal, DESIGN.md §6) until an answer of it arrives again.
    lost_ = true;
    ++counters_.peer_lost;
    seen_alive_ = counters_.late + counters_.commands_accepted;
    lost_at_exchange_ = counters_.exchanges;
    std::ostringstream text;
    text << "peer " << transport_->peerName() << " sent no accepted answer for " << formatNumber(config_.startup_timeout_s)
         << " s (startup_timeout_s)";
    if (refused_since_accept_ > 0) text << "; " << refusedText();
    text << "; the exchanges go on without waiting, on the failsafe (" << failsafeName() << ")";
    events_.push_back({"peer_lost", text.str()});
  }
}

// Free-running, after the first answer: silence longer than timeout_s applies the failsafe
// until an answer; silence for startup_timeout_s is a lost peer (nothing waits for it anyway).
void ExternalController::freeRunning(bool fresh) {
  if (!fresh && secondsSince(last_answer_wall_) > config_.timeout_s) {
    if (!silent_) ++counters_.timeouts;
    silent_ = true;
    applyFailsafe("no answer for more than " + formatNumber(config_.timeout_s) + " s");
    if (!free_lost_ && secondsSince(last_answer_wall_) >= config_.startup_timeout_s) {
      free_lost_ = true;
      ++counters_.peer_lost;
      lost_at_exchange_ = counters_.exchanges;
      events_.push_back({"peer_lost", "peer " + transport_->peerName() + " sent no accepted answer for " +
                                          formatNumber(config_.startup_timeout_s) +
                                          " s (startup_timeout_s); on the failsafe (" + failsafeName() +
                                          ") until it answers"});
    }
  } else {
    silent_ = false;
    if (free_lost_) {
      free_lost_ = false;
      events_.push_back({"peer_recovered", "peer " + transport_->peerName() + " answers again, after " +
                                               std::to_string(counters_.exchanges - 1 - lost_at_exchange_) +
                                               " exchanges given up for lost"});
    }
  }
}

void ExternalController::update(const Setpoint& setpoint, const Estimate& /*estimate*/,
                                std::vector<double>* sigma) {
  // Free-running answers that arrived since the last period (and anything stale).
  waiting_ = !config_.lockstep;
  const uint64_t accepted_before = counters_.commands_accepted;
  const uint64_t failsafe_before = counters_.failsafe_applied;
  drainStale();
  const bool fresh_free = counters_.commands_accepted > accepted_before;
  if (fresh_free) last_answer_wall_ = Clock::now();
  if (lost_ && counters_.late + counters_.commands_accepted > seen_alive_) {
    // A lost peer is back (its answers to earlier states arrive): wait for it again.
    lost_ = false;
    last_answer_wall_ = Clock::now();
    events_.push_back({"peer_recovered", "peer " + transport_->peerName() + " answers again, after " +
                                             std::to_string(counters_.exchanges - lost_at_exchange_) +
                                             " exchanges given up for lost"});
  }

  ++seq_;
  ++counters_.exchanges;
  buildState(setpoint);
  const auto sent_at = Clock::now();
  sendState();

  if (lost_) {
    // Given up for lost: the state goes out, the failsafe stays on, nothing is waited for
    // (a dead controller would otherwise hold every remaining exchange for timeout_s).
    ++counters_.lost_exchanges;
    ++counters_.timeouts;
    applyFailsafe("the peer is given up for lost");
  } else if (config_.lockstep || !any_accepted_) {
    awaitAnswer(sent_at);
  } else {
    freeRunning(fresh_free);
  }
  if (counters_.failsafe_applied == failsafe_before) on_failsafe_ = false;  // an answer came
  counters_.garbage_bytes = transport_->garbageBytes();
  sigma->assign(command_.begin(), command_.end());
}

std::vector<ControllerEvent> ExternalController::takeEvents() {
  std::vector<ControllerEvent> out;
  out.swap(events_);
  return out;
}

std::optional<LinkTotals> ExternalController::linkTotals() const {
  return LinkTotals{counters_.exchanges, counters_.failsafe_applied, counters_.timeouts};
}

void ExternalController::finish() {
  if (config_.protocol != LinkProtocol::kFramed) return;
  uint8_t buf[QSHL_HEADER_BYTES + QSHL_CRC_BYTES];
  const size_t n = qshl_pack_bye(seq_, static_cast<uint64_t>(tick_) * dt_ns_, buf, sizeof(buf));
  transport_->send(buf, n);
}

}  // namespace quadsim
