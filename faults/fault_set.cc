#include "faults/fault_set.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/format.h"
#include "engine/sensors/barometer.h"

namespace quadsim {
namespace {

// Automatic name of a fault without id: "m2_loss", "imu_gyro_x_bias", "link_loss".
std::string autoName(const FaultSpec& spec) {
  std::string out;
  switch (spec.target) {
    case FaultTarget::kMotor: out.append("m").append(std::to_string(spec.channel)); break;
    case FaultTarget::kSensor:
      out = spec.sensor;
      std::replace(out.begin(), out.end(), '.', '_');
      break;
    case FaultTarget::kLink: out = "link"; break;
  }
  return out.append("_").append(spec.kindName());
}

int64_t ticksOf(double s, double dt_s, int64_t at_least) {
  return std::max<int64_t>(at_least, std::llround(s / dt_s));
}

}  // namespace

FaultSet::FaultSet(const VehicleConfig& vehicle, uint64_t seed, double dt_s,
                   std::optional<GeodeticPoint> home, SensorsConfig sensors)
    : vehicle_(vehicle),
      sensors_(std::move(sensors)),
      seed_(seed),
      dt_s_(dt_s),
      last_command_(vehicle.rotors.size(), 0.0),
      link_(seed, dt_s) {
  QUADSIM_DEMAND(dt_s > 0);
  if (home) gps_frame_.emplace(*home);
}

FaultSet::SensorId FaultSet::sensorOf(SensorSignal s) {
  switch (s) {
    case SensorSignal::kImu:
    case SensorSignal::kGyro:
    case SensorSignal::kAccel: return SensorId::kImu;
    case SensorSignal::kBaro: return SensorId::kBaro;
    case SensorSignal::kMag: return SensorId::kMag;
    case SensorSignal::kGps: return SensorId::kGps;
  }
  return SensorId::kImu;
}

void FaultSet::reserveDelay(const FaultSpec& spec) {
  if (spec.target != FaultTarget::kSensor || spec.sensor_kind != SensorFaultKind::kDelay) return;
  const int64_t d = std::llround(spec.delay_s / dt_s_);
  switch (sensorOf(spec.signal)) {
    case SensorId::kImu: imu_line_.reserve(d); break;
    case SensorId::kBaro: baro_line_.reserve(d); break;
    case SensorId::kMag: mag_line_.reserve(d); break;
    case SensorId::kGps: gps_line_.reserve(d); break;
  }
}

size_t FaultSet::declare(const FaultSpec& spec) {
  if (spec.target == FaultTarget::kMotor)
    QUADSIM_DEMAND(spec.channel >= 0 && static_cast<size_t>(spec.channel) < vehicle_.rotors.size());
  // A taken name gets the first free suffix _2, _3, ...; names are never freed, so the
  // search for a base resumes where its last one stopped: declaring N faults is O(N), where
  // comparing each candidate with every entry was O(N^3) for N faults of one kind.
  const std::string base = spec.id.empty() ? autoName(spec) : spec.id;
  std::string name = base;
  if (names_.count(name) > 0) {
    int& n = next_suffix_.try_emplace(base, 2).first->second;
    do {
      name = base + "_" + std::to_string(n++);
    } while (names_.count(name) > 0);
  }
  names_.insert(name);
  Entry e(spec, name, NoiseSource(seed_, "fault." + name));
  entries_.push_back(std::move(e));
  reserveDelay(spec);
  return entries_.size() - 1;
}

std::string FaultSet::note(const Entry& e, const std::string& what) const {
  std::string out = e.spec.describe();
  std::string parts;
  if (!e.spec.id.empty()) parts.append("id ").append(e.spec.id);
  if (!what.empty()) parts.append(parts.empty() ? "" : ", ").append(what);
  if (!parts.empty()) out.append(" (").append(parts).append(")");
  return out;
}

void FaultSet::switchOff(Entry& e, int64_t tick, const std::string& reason) {
  e.end_tick = tick;
  e.off_reported = true;
  pending_.push_back({tick, tSeconds(tick), "fault_off", note(e, reason)});
  FiredFault& f = fired_[e.fired_index];
  f.off_tick = tick;
  f.off_t_s = tSeconds(tick);
  f.off_reason = reason;
}

void FaultSet::activate(const FaultSpec& spec, int64_t tick) {
  // Which entry: never fired, else inactive, else active (restart), else a new one.
  std::optional<size_t> pick;
  for (int pass = 0; pass < 3 && !pick; ++pass) {
    for (size_t i = 0; i < entries_.size() && !pick; ++i) {
      const Entry& e = entries_[i];
      if (!(e.spec == spec)) continue;
      const bool ok = pass == 0 ? !e.ever : (pass == 1 ? !e.active(tick) : true);
      if (ok) pick = i;
    }
  }
  const size_t index = pick ? *pick : declare(spec);
  Entry& e = entries_[index];
  if (e.active(tick)) switchOff(e, tick, "re-activated");

  e.ever = true;
  e.on_tick = tick;
  e.end_tick = spec.duration_s > 0 ? tick + ticksOf(spec.duration_s, dt_s_, 1) : kForever;
  e.ramp_ticks = spec.ramp_s > 0 ? ticksOf(spec.ramp_s, dt_s_, 1) : 0;
  e.ramp_reported = false;
  e.off_reported = false;
  e.state = SensorFaultState{};
  if (spec.target == FaultTarget::kMotor) {
    const auto ch = static_cast<size_t>(spec.channel);
    e.motor = resolveMotorFault(spec, vehicle_.rotors[ch].motor, dt_s_, last_command_[ch]);
  } else if (spec.target == FaultTarget::kSensor) {
    e.sensor = resolveSensorFault(spec, dt_s_);
  }

  std::string what;
  if (spec.ramp_s > 0) what.append("ramp_s ").append(formatNumber(spec.ramp_s));
  if (spec.duration_s > 0) what.append(what.empty() ? "" : ", ").append("duration_s ").append(formatNumber(spec.duration_s));
  pending_.push_back({tick, tSeconds(tick), "fault_on", note(e, what)});
  e.fired_index = fired_.size();
  FiredFault f;
  f.flag = "fault_" + e.name;
  f.id = spec.id;
  f.detail = spec.describe();
  f.on_tick = tick;
  f.on_t_s = tSeconds(tick);
  fired_.push_back(std::move(f));

  order_.erase(std::remove(order_.begin(), order_.end(), index), order_.end());
  order_.push_back(index);
}

void FaultSet::activate(size_t index, int64_t tick) {
  QUADSIM_DEMAND(index < entries_.size());
  const FaultSpec spec = entries_[index].spec;  // a copy: activate may add entries
  activate(spec, tick);
}

size_t FaultSet::clear(const std::string& id_or_all, int64_t tick) {
  size_t n = 0;
  for (const size_t i : order_) {
    Entry& e = entries_[i];
    if (!e.active(tick) || (id_or_all != "all" && e.spec.id != id_or_all)) continue;
    switchOff(e, tick, "cleared");
    ++n;
  }
  return n;
}

std::vector<FaultEvent> FaultSet::update(int64_t tick) {
  for (const size_t i : order_) {
    Entry& e = entries_[i];
    if (!e.ever) continue;
    const int64_t full = e.on_tick + e.ramp_ticks;
    if (e.ramp_ticks > 0 && !e.ramp_reported && full <= tick && full < e.end_tick) {
      e.ramp_reported = true;
      pending_.push_back({full, tSeconds(full), "fault_ramped", note(e, "ramp complete")});
    }
    if (!e.off_reported && e.end_tick <= tick) switchOff(e, e.end_tick, "duration over");
  }
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.tick < b.tick; });
  std::vector<FaultEvent> out;
  std::vector<FaultEvent> later;
  for (auto& ev : pending_) (ev.tick <= tick ? out : later).push_back(std::move(ev));
  pending_ = std::move(later);
  return out;
}

std::vector<std::string> FaultSet::flagNames() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back("fault_" + e.name);
  return out;
}

std::vector<double> FaultSet::flagValues(int64_t tick) const {
  std::vector<double> out;
  for (const auto& e : entries_) out.push_back(e.active(tick) ? e.fraction(tick) : 0.0);
  return out;
}

std::vector<std::string> FaultSet::activeDescriptions(int64_t tick) const {
  std::vector<std::string> out;
  for (const size_t i : order_)
    if (entries_[i].active(tick)) out.push_back(entries_[i].spec.describe());
  return out;
}

LinkFaultConfig FaultSet::linkFaults(int64_t tick) const {
  double keep_loss = 1, keep_corrupt = 1, keep_dup = 1;
  LinkFaultConfig c;
  for (const size_t i : order_) {
    const Entry& e = entries_[i];
    if (e.spec.target != FaultTarget::kLink || !e.active(tick)) continue;
    const double p = e.fraction(tick) * e.spec.pct / 100.0;
    switch (e.spec.link_kind) {
      case LinkFaultKind::kLoss: keep_loss *= 1 - p; break;
      case LinkFaultKind::kCorrupt: keep_corrupt *= 1 - p; break;
      case LinkFaultKind::kDuplicate: keep_dup *= 1 - p; break;
      case LinkFaultKind::kDelay: c.delay_s += e.fraction(tick) * e.spec.delay_s; break;
    }
  }
  c.loss_pct = 100 * (1 - keep_loss);
  c.corrupt_pct = 100 * (1 - keep_corrupt);
  c.duplicate_pct = 100 * (1 - keep_dup);
  return c;
}

PacketDecision FaultSet::decidePacket(int64_t tick, size_t packet_bytes) {
  return link_.decide(linkFaults(tick), packet_bytes);
}

PacketDecision FaultSet::decidePacket(int64_t tick, size_t packet_bytes, uint64_t key) const {
  return link_.decideKeyed(linkFaults(tick), packet_bytes, key);
}

RotorFaultEffect FaultSet::motorEffect(size_t channel, int64_t tick, double commanded) {
  QUADSIM_DEMAND(channel < last_command_.size());
  last_command_[channel] = commanded;
  RotorFaultEffect total;
  total.sigma = commanded;
  bool any = false;
  for (const size_t i : order_) {
    Entry& e = entries_[i];
    if (e.spec.target != FaultTarget::kMotor || static_cast<size_t>(e.spec.channel) != channel ||
        !e.active(tick))
      continue;
    const double normal = e.spec.motor_kind == MotorFaultKind::kNoise ? e.noise.normal() : 0.0;
    composeMotorEffect(&total, motorFaultEffect(e.motor, e.fraction(tick), tick - e.on_tick,
                                                total.sigma, normal));
    any = true;
  }
  if (any) finishMotorEffect(&total);
  return total;
}

FaultSet::SensorFaults FaultSet::activeOn(SensorId id, int64_t tick) {
  SensorFaults f;
  for (const size_t i : order_) {
    Entry& e = entries_[i];
    if (e.spec.target != FaultTarget::kSensor || sensorOf(e.spec.signal) != id || !e.active(tick))
      continue;
    switch (e.spec.sensor_kind) {
      case SensorFaultKind::kDropout: f.drop = true; break;
      case SensorFaultKind::kLoss: f.drop = f.lost = true; break;
      case SensorFaultKind::kDelay: f.delay_ticks += delayTicksAt(e.sensor, e.fraction(tick)); break;
      default: f.values.push_back(&e); break;
    }
  }
  return f;
}

Eigen::Vector3d FaultSet::applyValues(const std::vector<Entry*>& values, SensorSignal signal,
                                      int64_t tick, const Eigen::Vector3d& v,
                                      const Eigen::Vector3d& own_sigma) {
  Eigen::Vector3d out = v;
  for (Entry* e : values) {
    if (e->spec.signal != signal) continue;
    Eigen::Vector3d normals = Eigen::Vector3d::Zero();
    if (e->spec.sensor_kind == SensorFaultKind::kNoise) normals = e->noise.gaussian3(Eigen::Vector3d::Ones());
    out = applySensorValueFault(e->sensor, e->fraction(tick), tick, e->on_tick, dt_s_, out, own_sigma,
                                normals, &e->state);
  }
  return out;
}

template <typename Sample, typename Apply>
void FaultSet::process(int64_t tick, const SensorFaults& f, SampleDelayLine<Sample>* line,
                       Sample* delivered, Sample* io, Apply apply_values) {
  line->record(*io);
  // The candidate: the live fresh sample, or under delay the one produced d ticks ago.
  std::optional<Sample> cand;
  if (f.delay_ticks > 0) {
    if (const Sample* old = line->at(tick - f.delay_ticks)) {
      cand = *old;
      cand->tick = tick;
      cand->fresh = true;
    }
  } else if (io->fresh) {
    cand = *io;
  }
  if (f.drop) cand.reset();
  if (cand) {
    if (!f.values.empty()) apply_values(&*cand);
    *delivered = *cand;
    *io = *cand;
  } else {
    *io = delivered->tick >= 0 ? *delivered : Sample{};
    io->fresh = false;
  }
}

void FaultSet::corruptSensors(int64_t tick, SensorSamples* s) {
  const SensorsConfig& cfg = sensors_;

  const SensorFaults imu = activeOn(SensorId::kImu, tick);
  process(tick, imu, &imu_line_, &delivered_.imu, &s->imu, [&](ImuSample* x) {
    x->gyro_B_radps = applyValues(imu.values, SensorSignal::kGyro, tick, x->gyro_B_radps,
                                  ownWhiteSigma(SensorSignal::kGyro, cfg, 0));
    x->accel_B_mps2 = applyValues(imu.values, SensorSignal::kAccel, tick, x->accel_B_mps2,
                                  ownWhiteSigma(SensorSignal::kAccel, cfg, 0));
  });

  // Baro faults act on the altitude; the pressure follows through the ISA.
  const SensorFaults baro = activeOn(SensorId::kBaro, tick);
  process(tick, baro, &baro_line_, &delivered_.baro, &s->baro, [&](BaroSample* x) {
    const Eigen::Vector3d v = applyValues(baro.values, SensorSignal::kBaro, tick,
                                          Eigen::Vector3d(x->baro_alt_m, 0, 0),
                                          ownWhiteSigma(SensorSignal::kBaro, cfg, x->pressure_Pa));
    x->baro_alt_m = v.x();
    x->pressure_Pa = isa::pressure_Pa(v.x());
  });

  const SensorFaults mag = activeOn(SensorId::kMag, tick);
  process(tick, mag, &mag_line_, &delivered_.mag, &s->mag, [&](MagSample* x) {
    x->mag_B_gauss = applyValues(mag.values, SensorSignal::kMag, tick, x->mag_B_gauss,
                                 ownWhiteSigma(SensorSignal::kMag, cfg, 0));
  });

  // GPS faults act on the position in ENU about gps_frame_; velocity only under stuck.
  const SensorFaults gps = activeOn(SensorId::kGps, tick);
  process(tick, gps, &gps_line_, &delivered_.gps, &s->gps, [&](GpsSample* x) {
    if (!gps_frame_) gps_frame_.emplace(x->position);
    const Eigen::Vector3d p_W = gps_frame_->enuFromGeodetic(x->position);
    x->position = gps_frame_->geodeticFromEnu(
        applyValues(gps.values, SensorSignal::kGps, tick, p_W, ownWhiteSigma(SensorSignal::kGps, cfg, 0)));
    // A receiver stuck on all axes repeats its whole fix, velocity included.
    for (Entry* e : gps.values) {
      if (e->spec.sensor_kind != SensorFaultKind::kStuck || e->spec.axes != kAllAxes) continue;
      if (!e->state.aux_captured) {
        e->state.held_aux = x->vel_NED_mps;
        e->state.aux_captured = true;
      }
      x->vel_NED_mps += e->fraction(tick) * (e->state.held_aux - x->vel_NED_mps);
    }
  });
  if (gps.lost) s->gps.fix = GpsFix::kNone;
}

}  // namespace quadsim
