#include "fc/flight_computer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "app/scenario/flight_software.h"
#include "engine/core/euler.h"

namespace quadsim {

namespace {

// The name of a protocol error code (hil/quadsim_hil.h), as the link's counters name it.
std::string protocolError(int r) {
  switch (r) {
    case QSHL_ERR_TRUNCATED: return "truncated";
    case QSHL_ERR_OVERSIZED: return "oversized";
    case QSHL_ERR_MAGIC: return "bad_magic";
    case QSHL_ERR_VERSION: return "bad_version";
    case QSHL_ERR_CRC: return "bad_crc";
    case QSHL_ERR_TYPE: return "bad_type";
    case QSHL_ERR_NAN: return "nan";
    case QSHL_ERR_RANGE: return "out_of_range";
    default: return "bad_count";
  }
}

}  // namespace

std::vector<uint8_t> FlightComputer::reject(size_t bytes, const std::string& why) {
  ++rejected_;
  last_rejection_ = std::to_string(bytes) + " bytes, " + why;
  return {};
}

FlightComputer::FlightComputer(const ScenarioConfig& sc, LinkProtocol protocol)
    : scenario_(sc),
      protocol_(protocol),
      control_dt_s_(1.0 / sc.link.rate_hz),
      controller_(makeBuiltInController(ControllerType::kCascaded, sc.vehicle, sc.link.rate_hz)),
      commander_([](const std::string&, const std::string&) {}),
      sigma_(sc.vehicle.rotors.size(), 0.0) {
  // The estimator the simulator's own controllers fly on, set up the same way.
  if (protocol == LinkProtocol::kFramed) estimator_ = makeEstimator(sc);
}

std::vector<uint8_t> FlightComputer::answer(const std::vector<uint8_t>& m) {
  if (protocol_ == LinkProtocol::kFramed) return answerFramed(m);
  float state[9];
  if (protocol_ == LinkProtocol::kRaw) {
    if (m.size() != QSHL_RAW_STATE_BYTES)
      return reject(m.size(), "expected a " + std::to_string(QSHL_RAW_STATE_BYTES) + "-byte raw state");
    qshl_raw_parse_state(m.data(), state);
    return answerRaw(state, 0, static_cast<double>(raw_messages_) * control_dt_s_);
  }
  double f[10];  // t_s and the 9 floats; the seq must be a plain unsigned 32-bit integer
  uint32_t seq = 0;
  if (const int r = qshl_ascii_parse_seq(reinterpret_cast<const char*>(m.data()), m.size(), "STA", &seq, f, 10);
      r != QSHL_OK)
    return reject(m.size(), "not an ASCII state (" + protocolError(r) + ")");
  if (has_last_ && seq == last_seq_) return last_answer_;
  for (int i = 0; i < 9; ++i) state[i] = static_cast<float>(f[1 + i]);
  return answerRaw(state, seq, f[0]);
}

// Feeds the estimator every sample of the message, tick by tick in order, as the simulator
// fed its own: the samples of one tick together, only those that are new.
void FlightComputer::replaySamples(const qshl_state& s) {
  std::set<uint32_t> ticks;
  for (unsigned i = 0; i < s.n_imu; ++i) ticks.insert(s.imu[i].tick);
  if (s.fresh & QSHL_FRESH_BARO) ticks.insert(s.baro.tick);
  if (s.fresh & QSHL_FRESH_MAG) ticks.insert(s.mag.tick);
  if (s.fresh & QSHL_FRESH_GPS) ticks.insert(s.gps.tick);
  for (const uint32_t t : ticks) {
    SensorSamples x;
    for (unsigned i = 0; i < s.n_imu; ++i) {
      if (s.imu[i].tick != t) continue;
      x.imu.tick = t;
      x.imu.fresh = true;
      x.imu.gyro_B_radps = Eigen::Vector3f(s.imu[i].gyro_radps).cast<double>();
      x.imu.accel_B_mps2 = Eigen::Vector3f(s.imu[i].accel_mps2).cast<double>();
    }
    if ((s.fresh & QSHL_FRESH_BARO) && s.baro.tick == t) {
      x.baro.tick = t;
      x.baro.fresh = true;
      x.baro.baro_alt_m = s.baro.alt_m;
      x.baro.pressure_Pa = s.baro.pressure_pa;
    }
    if ((s.fresh & QSHL_FRESH_MAG) && s.mag.tick == t) {
      x.mag.tick = t;
      x.mag.fresh = true;
      x.mag.mag_B_gauss = Eigen::Vector3f(s.mag.field_gauss).cast<double>();
    }
    if ((s.fresh & QSHL_FRESH_GPS) && s.gps.tick == t) {
      x.gps.tick = t;
      x.gps.fresh = true;
      x.gps.measured_tick = s.gps.measured_tick;
      x.gps.fix = s.gps_fix == 3 ? GpsFix::k3d : GpsFix::kNone;  // anything else: no fix
      x.gps.position = GeodeticPoint{s.gps.lat_deg, s.gps.lon_deg, s.gps.alt_m};
      x.gps.vel_NED_mps = Eigen::Vector3f(s.gps.vel_ned_mps).cast<double>();
      x.gps.eph_m = s.gps.eph_m;
      x.gps.epv_m = s.gps.epv_m;
    }
    estimator_->update(x);
  }
}

std::vector<uint8_t> FlightComputer::answerFramed(const std::vector<uint8_t>& m) {
  qshl_state s;
  if (const int r = qshl_parse_state(m.data(), m.size(), &s); r != QSHL_OK) {
    if (qshl_message_type(m.data(), m.size()) != QSHL_BYE) return reject(m.size(), "not a framed state (" + protocolError(r) + ")");
    done_ = true;
    return {};
  }
  if (has_last_ && s.seq == last_seq_) return last_answer_;

  // What the vehicle is doing: the estimate (or the truth), and the commander's set point.
  Estimate est;
  if (estimator_) {
    replaySamples(s);
    est = estimator_->estimate();
  } else {
    est.p_WB = Eigen::Vector3f(s.pos_m).cast<double>();
    est.v_WB_W = Eigen::Vector3f(s.vel_mps).cast<double>();
    est.q_WB = Eigen::Quaterniond(s.quat_wxyz[0], s.quat_wxyz[1], s.quat_wxyz[2], s.quat_wxyz[3]).normalized();
    est.w_WB_B = Eigen::Vector3f(s.rates_radps).cast<double>();
  }
  Setpoint sp;
  sp.mode = s.sp_mode == QSHL_SP_POSITION ? Setpoint::Mode::kPosition
            : s.sp_mode == QSHL_SP_ATTITUDE ? Setpoint::Mode::kAttitude : Setpoint::Mode::kIdle;
  sp.p_W = Eigen::Vector3f(s.sp_pos_m).cast<double>();
  sp.v_ff_W = Eigen::Vector3f(s.sp_vel_ff_mps).cast<double>();
  sp.yaw_rad = s.sp_yaw_rad;
  sp.roll_rad = s.sp_roll_rad;
  sp.pitch_rad = s.sp_pitch_rad;
  sp.climb_rate_mode = s.sp_climb_rate_mode != 0;
  sp.climb_rate_mps = s.sp_climb_rate_mps;
  sp.speed_limit_mps = s.sp_speed_limit_mps;

  if (s.flags & QSHL_FLAG_ARMED) {
    controller_->update(sp, est, &sigma_);
  } else {
    std::fill(sigma_.begin(), sigma_.end(), 0.0);
    controller_->reset();
  }

  qshl_command c{};
  c.seq = s.seq;
  c.time_ns = s.time_ns;
  c.n_motors = static_cast<uint8_t>(sigma_.size());
  for (size_t i = 0; i < sigma_.size(); ++i) c.sigma[i] = static_cast<float>(sigma_[i]);
  std::vector<uint8_t> out(qshl_command_bytes(c.n_motors));
  qshl_pack_command(&c, out.data(), out.size());
  has_last_ = true;
  last_seq_ = s.seq;
  last_answer_ = out;
  ++answered_;
  return out;
}

std::vector<uint8_t> FlightComputer::answerRaw(const float state[9], uint32_t seq, double t_s) {
  ++raw_messages_;
  // The 9 floats: roll, pitch, yaw, x, y, z (world ENU), p, q, r (body FLU).
  Estimate est;
  est.q_WB = quatFromEuler(state[0], state[1], state[2]);
  est.p_WB = Eigen::Vector3d(state[3], state[4], state[5]);
  est.w_WB_B = Eigen::Vector3d(state[6], state[7], state[8]);
  est.v_WB_W = has_previous_ ? Eigen::Vector3d((est.p_WB - previous_p_W_) / control_dt_s_)
                             : Eigen::Vector3d::Zero();
  previous_p_W_ = est.p_WB;
  has_previous_ = true;

  // The scenario's timeline, on this side: entries due by now, in file order.
  const auto tick = static_cast<int64_t>(std::llround(t_s * scenario_.world.rate_hz));
  while (next_entry_ < scenario_.timeline.size() && scenario_.timeline[next_entry_].tick <= tick) {
    const TimelineEntry& e = scenario_.timeline[next_entry_++];
    if (e.kind == TimelineEntry::Kind::kCommand) commander_.apply(e.command, est);
  }
  const double rest_z = scenario_.vehicle.collision.bottom_m();
  commander_.update(control_dt_s_, est, est.p_WB.z() < rest_z + 0.01);

  if (commander_.armed()) {
    controller_->update(commander_.setpoint(), est, &sigma_);
  } else {
    std::fill(sigma_.begin(), sigma_.end(), 0.0);
    controller_->reset();
  }
  std::vector<float> sigma(sigma_.begin(), sigma_.end());
  std::vector<uint8_t> out;
  if (protocol_ == LinkProtocol::kRaw) {
    out.resize(4 * sigma.size());
    qshl_raw_pack_command(sigma.data(), static_cast<unsigned>(sigma.size()), out.data());
  } else {
    char line[QSHL_ASCII_MAX_LINE];
    const size_t n = qshl_ascii_format_command(line, sizeof(line), seq, sigma.data(),
                                               static_cast<unsigned>(sigma.size()));
    out.assign(line, line + n);
    has_last_ = true;
    last_seq_ = seq;
    last_answer_ = out;
  }
  ++answered_;
  return out;
}

}  // namespace quadsim
