// Sensor fault models (DESIGN.md §4), applied to a sample right where it leaves the sensor
// pipeline (STYLE.md 6). Every signal is handled as three axes: gyro [rad/s], accel
// [m/s^2] and mag [gauss] in body FLU; baro as its altitude [m, MSL] on x (pressure is
// recomputed from it through the ISA); gps as position ENU [m] about a fixed local frame
// (fault_set.h). Formulas and the ramp ("magnitude fraction" f) are in fault_spec.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/sensors/sensors.h"
#include "faults/fault_spec.h"

namespace quadsim {

/// A value fault on one sensor signal with its times resolved in ticks.
struct SensorFaultParams {
  SensorFaultKind kind = SensorFaultKind::kBias;
  unsigned axes = kAllAxes;
  double value = 0;              // bias
  double rate = 0;               // drift [unit/s]
  bool noise_is_scale = true;    // noise: scale x own sigma, or sigma
  double noise = 0;              // the scale or the sigma
  double factor = 1;             // scale
  double magnitude = 0;          // spike
  int64_t period_ticks = 1;      // spike: max(1, round(period_s / dt))
  int64_t delay_ticks = 0;       // delay: round(delay_s / dt)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // glitch [m ENU], interference [gauss]
};

SensorFaultParams resolveSensorFault(const FaultSpec& spec, double dt_s);

/// What a value fault carries between samples.
struct SensorFaultState {
  bool captured = false;                             // stuck: held values taken
  Eigen::Vector3d held = Eigen::Vector3d::Zero();    // stuck
  bool aux_captured = false;                         // stuck gps (all axes): velocity taken
  Eigen::Vector3d held_aux = Eigen::Vector3d::Zero();  // ... the held NED velocity
  int64_t next_spike_tick = -1;                      // spike: -1 = the activation tick
};

/// Per-sample sigma of the sensor's own white noise, per axis, in the units above:
/// density / sqrt(1 / rate_hz) for gyro, accel, mag and gps position (pos_xy, pos_xy,
/// pos_z); for baro noise_rms_Pa times |dh/dp| of the ISA at `pressure_Pa`, on x.
Eigen::Vector3d ownWhiteSigma(SensorSignal signal, const SensorsConfig& config, double pressure_Pa);

/// Applies one value fault (bias, drift, noise, scale, stuck, spike, glitch, interference)
/// to `v` on the axes of p.axes, for a sample at `sample_tick` of a fault active since
/// `on_tick`, with magnitude fraction f:
///   bias         v + f value
///   drift        v + f rate (sample_tick - on_tick) dt
///   noise        v + f k sigma_i n_i   (k sigma_i = scale x own_sigma_i, or sigma)
///   scale        v ((1 - f) + f factor)
///   stuck        (1 - f) v + f held, held = v of the first sample seen while active
///   spike        v + f magnitude on the first sample at or after on_tick + k period
///   glitch, interference   v + f offset (all axes)
/// `normals` are three N(0, 1) draws (drawn by the caller for every sample of a noise
/// fault, so the stream position does not depend on the axes).
Eigen::Vector3d applySensorValueFault(const SensorFaultParams& p, double f, int64_t sample_tick,
                                      int64_t on_tick, double dt_s, const Eigen::Vector3d& v,
                                      const Eigen::Vector3d& own_sigma,
                                      const Eigen::Vector3d& normals, SensorFaultState* state);

/// Delay ticks of a delay fault at magnitude fraction f: round(f delay_ticks).
int64_t delayTicksAt(const SensorFaultParams& p, double f);

/// Ring buffer of one sensor's fresh samples keyed by tick (slot tick % capacity), so a
/// delay fault can deliver the sample produced exactly d ticks ago.
template <typename Sample>
class SampleDelayLine {
 public:
  /// Keeps samples up to `max_delay_ticks` old.
  explicit SampleDelayLine(int64_t max_delay_ticks = 0)
      : slots_(static_cast<size_t>(max_delay_ticks + 1)) {}

  /// Grows the horizon (drops nothing already stored that still fits).
  void reserve(int64_t max_delay_ticks) {
    if (static_cast<size_t>(max_delay_ticks + 1) <= slots_.size()) return;
    std::vector<Sample> old = std::move(slots_);
    slots_.assign(static_cast<size_t>(max_delay_ticks + 1), Sample{});
    for (const Sample& s : old)
      if (s.tick >= 0) slot(s.tick) = s;
  }

  /// Stores a fresh sample under its tick.
  void record(const Sample& s) {
    if (s.fresh && s.tick >= 0) slot(s.tick) = s;
  }

  /// The fresh sample produced at `tick`, or nullptr if none was stored or its slot has been
  /// reused (always the case beyond the horizon).
  const Sample* at(int64_t tick) const {
    if (tick < 0) return nullptr;
    const Sample& s = slots_[static_cast<size_t>(tick % static_cast<int64_t>(slots_.size()))];
    return s.tick == tick ? &s : nullptr;
  }

  int64_t horizonTicks() const { return static_cast<int64_t>(slots_.size()) - 1; }

 private:
  Sample& slot(int64_t tick) {
    return slots_[static_cast<size_t>(tick % static_cast<int64_t>(slots_.size()))];
  }
  std::vector<Sample> slots_;
};

}  // namespace quadsim
