#include "faults/sensor_fault.h"

#include <algorithm>
#include <cmath>

#include "engine/core/noise.h"
#include "engine/sensors/barometer.h"

namespace quadsim {

SensorFaultParams resolveSensorFault(const FaultSpec& spec, double dt_s) {
  SensorFaultParams p;
  p.kind = spec.sensor_kind;
  p.axes = spec.axes;
  p.value = spec.value;
  p.rate = spec.rate;
  p.noise_is_scale = spec.noise_is_scale;
  p.noise = spec.noise_is_scale ? spec.noise_scale : spec.sigma;
  p.factor = spec.factor;
  p.magnitude = spec.magnitude;
  if (spec.sensor_kind == SensorFaultKind::kSpike)
    p.period_ticks = std::max<int64_t>(1, std::llround(spec.period_s / dt_s));
  p.delay_ticks = std::llround(spec.delay_s / dt_s);
  if (spec.sensor_kind == SensorFaultKind::kGlitch)
    p.offset = {spec.offset_m[0], spec.offset_m[1], spec.offset_m[2]};
  if (spec.sensor_kind == SensorFaultKind::kInterference)
    p.offset = {spec.field_gauss[0], spec.field_gauss[1], spec.field_gauss[2]};
  return p;
}

Eigen::Vector3d ownWhiteSigma(SensorSignal signal, const SensorsConfig& c, double pressure_Pa) {
  const auto axes = [](const NoiseConfig3& n, double rate_hz) {
    const double dt = 1.0 / rate_hz;
    return Eigen::Vector3d(whiteSigma(n.x.density_per_rthz, dt), whiteSigma(n.y.density_per_rthz, dt),
                           whiteSigma(n.z.density_per_rthz, dt));
  };
  switch (signal) {
    case SensorSignal::kGyro: return axes(c.imu.gyro, c.imu.rate_hz);
    case SensorSignal::kAccel: return axes(c.imu.accel, c.imu.rate_hz);
    case SensorSignal::kMag: return axes(c.mag.noise, c.mag.rate_hz);
    case SensorSignal::kGps:
      return axes({c.gps.pos_xy, c.gps.pos_xy, c.gps.pos_z}, c.gps.rate_hz);
    case SensorSignal::kBaro: {
      // h = (1 - (p/p0)^(1/n)) / k  =>  |dh/dp| = (p/p0)^(1/n - 1) / (n k p0).
      const double p0 = isa::kSeaLevelPressure_Pa, n = isa::kExponent;
      const double dhdp = std::pow(pressure_Pa / p0, 1.0 / n - 1.0) / (n * isa::kAltitudeFactor_pm * p0);
      return {c.baro.noise_rms_Pa * dhdp, 0, 0};
    }
    case SensorSignal::kImu: break;
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d applySensorValueFault(const SensorFaultParams& p, double f, int64_t sample_tick,
                                      int64_t on_tick, double dt_s, const Eigen::Vector3d& v,
                                      const Eigen::Vector3d& own_sigma,
                                      const Eigen::Vector3d& normals, SensorFaultState* state) {
  Eigen::Vector3d add = Eigen::Vector3d::Zero();  // per-axis change before masking
  switch (p.kind) {
    case SensorFaultKind::kBias:
      add.setConstant(f * p.value);
      break;
    case SensorFaultKind::kDrift:
      add.setConstant(f * p.rate * static_cast<double>(sample_tick - on_tick) * dt_s);
      break;
    case SensorFaultKind::kNoise: {
      const Eigen::Vector3d sigma = p.noise_is_scale ? Eigen::Vector3d(p.noise * own_sigma)
                                                     : Eigen::Vector3d::Constant(p.noise);
      add = f * sigma.cwiseProduct(normals);
      break;
    }
    case SensorFaultKind::kScale: {
      const double k = (1 - f) + f * p.factor;  // exactly factor at full magnitude
      Eigen::Vector3d out = v;
      for (int i = 0; i < 3; ++i)
        if (p.axes & (1u << i)) out[i] = v[i] * k;
      return out;
    }
    case SensorFaultKind::kStuck:
      if (!state->captured) {
        state->held = v;
        state->captured = true;
      }
      {
        // (1 - f) v + f held: exactly held at full magnitude.
        Eigen::Vector3d out = v;
        for (int i = 0; i < 3; ++i)
          if (p.axes & (1u << i)) out[i] = (1 - f) * v[i] + f * state->held[i];
        return out;
      }
    case SensorFaultKind::kSpike: {
      if (state->next_spike_tick < 0) state->next_spike_tick = on_tick;
      if (sample_tick >= state->next_spike_tick) {
        add.setConstant(f * p.magnitude);
        const int64_t k = (sample_tick - on_tick) / p.period_ticks + 1;
        state->next_spike_tick = on_tick + k * p.period_ticks;
      }
      break;
    }
    case SensorFaultKind::kGlitch:
    case SensorFaultKind::kInterference:
      return v + f * p.offset;
    case SensorFaultKind::kDropout:
    case SensorFaultKind::kDelay:
    case SensorFaultKind::kLoss:
      return v;
  }
  Eigen::Vector3d out = v;
  for (int i = 0; i < 3; ++i)
    if (p.axes & (1u << i)) out[i] += add[i];
  return out;
}

int64_t delayTicksAt(const SensorFaultParams& p, double f) {
  return std::llround(f * static_cast<double>(p.delay_ticks));
}

}  // namespace quadsim
