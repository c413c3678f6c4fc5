#include "engine/sensors/barometer.h"

#include <cmath>

namespace quadsim {
namespace isa {
double pressure_Pa(double h_m) {
  return kSeaLevelPressure_Pa * std::pow(1 - kAltitudeFactor_pm * h_m, kExponent);
}
double altitude_m(double pressure_Pa) {
  return (1 - std::pow(pressure_Pa / kSeaLevelPressure_Pa, 1 / kExponent)) / kAltitudeFactor_pm;
}
double temperature_K(double h_m) { return kSeaLevelTemperature_K - kLapseRate_Kpm * h_m; }
}  // namespace isa

namespace {
const BarometerConfig& validated(const BarometerConfig& c, const SensorContext& ctx) {
  samplePeriodTicks(ctx, c.rate_hz, "sensors.baro.rate_hz");
  validateNonNegative(ctx, c.noise_rms_Pa, "sensors.baro.noise_rms_Pa");
  validateFinite(ctx, c.drift_Pa_per_s, "sensors.baro.drift_Pa_per_s");
  validateNoise(ctx, c.bias, "sensors.baro.bias");
  return c;
}

// The process for one sample period: the RMS becomes the density that gives it.
AxisNoiseConfig processConfig(const BarometerConfig& c, double period_s) {
  AxisNoiseConfig a = c.bias;
  a.density_per_rthz = c.noise_rms_Pa * std::sqrt(period_s);
  return a;
}
}  // namespace

Barometer::Barometer(const BarometerConfig& config, const SensorContext& context)
    : config_(validated(config, context)),
      period_ticks_(samplePeriodTicks(context, config.rate_hz, "sensors.baro.rate_hz")),
      sample_due_(period_ticks_),
      physics_dt_s_(context.dt_s()),
      home_alt_m_(context.home.alt_m),
      noise_(processConfig(config, static_cast<double>(period_ticks_) * physics_dt_s_),
             static_cast<double>(period_ticks_) * physics_dt_s_, context.scenario_seed,
             std::string(context.name_prefix).append("baro")) {}

void Barometer::update(int64_t tick, const BodyState& truth, BaroSample* sample) {
  sample->fresh = false;
  if (!sample_due_.due(tick)) return;
  const double h_m = home_alt_m_ + truth.p_WB.z();
  const double t_s = static_cast<double>(tick) * physics_dt_s_;  // STYLE.md 8: from the tick
  sample->tick = tick;
  sample->fresh = true;
  sample->pressure_Pa = noise_.corrupt(isa::pressure_Pa(h_m)) + config_.drift_Pa_per_s * t_s;
  sample->baro_alt_m = isa::altitude_m(sample->pressure_Pa);
  sample->temperature_K = isa::temperature_K(h_m);
}

}  // namespace quadsim
