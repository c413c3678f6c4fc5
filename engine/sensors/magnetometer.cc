#include "engine/sensors/magnetometer.h"

#include <Eigen/Geometry>
#include <cmath>

#include "engine/core/euler.h"

namespace quadsim {
namespace {
const MagnetometerConfig& validated(const MagnetometerConfig& c, const SensorContext& ctx) {
  samplePeriodTicks(ctx, c.rate_hz, "sensors.mag.rate_hz");
  validateFinite(ctx, c.field.declination_deg, "sensors.mag.field.declination_deg");
  validateFinite(ctx, c.field.inclination_deg, "sensors.mag.field.inclination_deg");
  validateNonNegative(ctx, c.field.strength_gauss, "sensors.mag.field.strength_gauss");
  validateNoise(ctx, c.noise, "sensors.mag.noise");
  return c;
}
}  // namespace

Eigen::Vector3d earthField_W_gauss(const MagneticFieldConfig& field) {
  const double d = degToRad(field.declination_deg);
  const double i = degToRad(field.inclination_deg);
  const double h = field.strength_gauss * std::cos(i);
  return {h * std::sin(d), h * std::cos(d), -field.strength_gauss * std::sin(i)};
}

Magnetometer::Magnetometer(const MagnetometerConfig& config, const SensorContext& context)
    : config_(validated(config, context)),
      period_ticks_(samplePeriodTicks(context, config.rate_hz, "sensors.mag.rate_hz")),
      sample_due_(period_ticks_),
      field_W_gauss_(earthField_W_gauss(config.field)),
      noise_(config.noise, static_cast<double>(period_ticks_) * context.dt_s(),
             context.scenario_seed, std::string(context.name_prefix).append("mag")) {}

void Magnetometer::update(int64_t tick, const BodyState& truth, MagSample* sample) {
  sample->fresh = false;
  if (!sample_due_.due(tick)) return;
  sample->tick = tick;
  sample->fresh = true;
  sample->mag_B_gauss = noise_.corrupt(truth.q_WB.normalized().conjugate() * field_W_gauss_);
}

}  // namespace quadsim
