#include "engine/sensors/gps.h"

#include <cmath>
#include <sstream>

#include "engine/core/errors.h"

namespace quadsim {
namespace {
const GpsConfig& validated(const GpsConfig& c, const SensorContext& ctx) {
  samplePeriodTicks(ctx, c.rate_hz, "sensors.gps.rate_hz");
  if (c.rate_hz < kGpsMinRate_hz || c.rate_hz > kGpsMaxRate_hz) {
    std::ostringstream msg;
    msg << "expected " << kGpsMinRate_hz << ".." << kGpsMaxRate_hz << " Hz, got " << c.rate_hz;
    throw InputError(ctx.config_file, 0, "sensors.gps.rate_hz", msg.str());
  }
  validateNonNegative(ctx, c.latency_s, "sensors.gps.latency_s");
  const double ticks = c.latency_s * ctx.physics_rate_hz;
  if (std::abs(ticks - std::round(ticks)) > 1e-6) {
    std::ostringstream msg;
    msg << "latency " << c.latency_s << " s is not a whole number of physics ticks ("
        << ctx.physics_rate_hz << " Hz)";
    throw InputError(ctx.config_file, 0, "sensors.gps.latency_s", msg.str());
  }
  validateNoise(ctx, c.pos_xy, "sensors.gps.pos_xy");
  validateNoise(ctx, c.pos_z, "sensors.gps.pos_z");
  validateNoise(ctx, c.vel_xy, "sensors.gps.vel_xy");
  validateNoise(ctx, c.vel_z, "sensors.gps.vel_z");
  validateNonNegative(ctx, c.eph_m, "sensors.gps.eph_m");
  validateNonNegative(ctx, c.epv_m, "sensors.gps.epv_m");
  return c;
}
}  // namespace

Gps::Gps(const GpsConfig& config, const SensorContext& context)
    : config_(validated(config, context)),
      period_ticks_(samplePeriodTicks(context, config.rate_hz, "sensors.gps.rate_hz")),
      sample_due_(period_ticks_),
      latency_ticks_(static_cast<int64_t>(std::llround(config.latency_s * context.physics_rate_hz))),
      frame_(context.home),
      pos_noise_({config.pos_xy, config.pos_xy, config.pos_z},
                 static_cast<double>(period_ticks_) * context.dt_s(), context.scenario_seed,
                 std::string(context.name_prefix).append("gps.pos")),
      vel_noise_({config.vel_xy, config.vel_xy, config.vel_z},
                 static_cast<double>(period_ticks_) * context.dt_s(), context.scenario_seed,
                 std::string(context.name_prefix).append("gps.vel")),
      history_(static_cast<size_t>(latency_ticks_ + 1)) {}

void Gps::update(int64_t tick, const BodyState& truth, GpsSample* sample) {
  QUADSIM_DEMAND(tick > last_tick_);
  last_tick_ = tick;
  const auto slot = [this](int64_t t) -> GpsHistoryEntry& {
    return history_[static_cast<size_t>(t % static_cast<int64_t>(history_.size()))];
  };
  slot(tick) = {tick, truth.p_WB, truth.v_WB_W};

  sample->fresh = false;
  if (!sample_due_.due(tick)) return;
  const int64_t measured = tick - latency_ticks_;
  if (measured < 0) return;
  const GpsHistoryEntry& past = slot(measured);
  if (past.tick != measured) return;  // that tick was never recorded

  const Eigen::Vector3d p_W = pos_noise_.corrupt(past.p_WB);
  const Eigen::Vector3d v_W = vel_noise_.corrupt(past.v_WB_W);
  sample->tick = tick;
  sample->fresh = true;
  sample->measured_tick = measured;
  sample->fix = GpsFix::k3d;
  sample->position = frame_.geodeticFromEnu(p_W);
  sample->vel_NED_mps = nedFromEnu(v_W);
  sample->eph_m = config_.eph_m;
  sample->epv_m = config_.epv_m;
}

}  // namespace quadsim
