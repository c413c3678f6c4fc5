#include "engine/sensors/sensor_context.h"

#include <cmath>
#include <sstream>

#include "engine/core/errors.h"
#include "engine/core/format.h"

namespace quadsim {
namespace {
}  // namespace

int64_t samplePeriodTicks(const SensorContext& ctx, double rate_hz, const std::string& key) {
  if (!(std::isfinite(ctx.physics_rate_hz) && ctx.physics_rate_hz > 0)) {
    throw InputError(ctx.config_file, 0, "physics.rate_hz",
                     std::string("expected a positive rate, got ").append(formatNumber(ctx.physics_rate_hz)));
  }
  if (!(std::isfinite(rate_hz) && rate_hz > 0)) {
    throw InputError(ctx.config_file, 0, key,
                     std::string("expected a positive rate, got ").append(formatNumber(rate_hz)));
  }
  const double ratio = ctx.physics_rate_hz / rate_hz;
  const double ticks = std::round(ratio);
  if (ticks < 1 || std::abs(ratio - ticks) > 1e-9 * ratio) {
    std::string msg = "rate ";
    msg.append(formatNumber(rate_hz)).append(" Hz does not divide the physics rate ");
    msg.append(formatNumber(ctx.physics_rate_hz)).append(" Hz");
    throw InputError(ctx.config_file, 0, key, msg);
  }
  return static_cast<int64_t>(ticks);
}

void validateNonNegative(const SensorContext& ctx, double value, const std::string& key) {
  if (!(std::isfinite(value) && value >= 0)) {
    throw InputError(ctx.config_file, 0, key,
                     std::string("expected a finite value >= 0, got ").append(formatNumber(value)));
  }
}

void validateFinite(const SensorContext& ctx, double value, const std::string& key) {
  if (!std::isfinite(value)) {
    throw InputError(ctx.config_file, 0, key,
                     std::string("expected a finite value, got ").append(formatNumber(value)));
  }
}

void validateNoise(const SensorContext& ctx, const AxisNoiseConfig& c, const std::string& key) {
  validateNonNegative(ctx, c.density_per_rthz, std::string(key).append(".density_per_rthz"));
  validateNonNegative(ctx, c.random_walk_per_s_rthz,
                      std::string(key).append(".random_walk_per_s_rthz"));
  validateNonNegative(ctx, c.correlation_time_s, std::string(key).append(".correlation_time_s"));
  validateNonNegative(ctx, c.turn_on_sigma, std::string(key).append(".turn_on_sigma"));
}

void validateNoise(const SensorContext& ctx, const NoiseConfig3& c, const std::string& key) {
  validateNoise(ctx, c.x, std::string(key).append(".x"));
  validateNoise(ctx, c.y, std::string(key).append(".y"));
  validateNoise(ctx, c.z, std::string(key).append(".z"));
}

}  // namespace quadsim
