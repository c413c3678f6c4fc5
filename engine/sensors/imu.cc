#include "engine/sensors/imu.h"

#include "engine/core/errors.h"

namespace quadsim {
namespace {
const ImuConfig& validated(const ImuConfig& c, const SensorContext& ctx) {
  samplePeriodTicks(ctx, c.rate_hz, "sensors.imu.rate_hz");
  validateNoise(ctx, c.gyro, "sensors.imu.gyro");
  validateNoise(ctx, c.accel, "sensors.imu.accel");
  return c;
}
}  // namespace

Eigen::Vector3d specificForce_B(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& a_W,
                                const Eigen::Vector3d& g_W) {
  return q_WB.normalized().conjugate() * (a_W - g_W);
}

Imu::Imu(const ImuConfig& config, const SensorContext& context)
    : config_(validated(config, context)),
      period_ticks_(samplePeriodTicks(context, config.rate_hz, "sensors.imu.rate_hz")),
      sample_due_(period_ticks_),
      physics_dt_s_(context.dt_s()),
      g_W_(0, 0, -context.gravity_mps2),
      gyro_noise_(config.gyro, static_cast<double>(period_ticks_) * physics_dt_s_,
                  context.scenario_seed, std::string(context.name_prefix).append("imu.gyro")),
      accel_noise_(config.accel, static_cast<double>(period_ticks_) * physics_dt_s_,
                   context.scenario_seed, std::string(context.name_prefix).append("imu.accel")) {}

void Imu::update(int64_t tick, const BodyState& truth, ImuSample* sample) {
  QUADSIM_DEMAND(tick > state_.previous_tick);
  // Mean acceleration over the last physics step; zero if that step was not seen.
  const bool have_previous = state_.previous_tick >= 0 && state_.previous_tick == tick - 1;
  const Eigen::Vector3d a_W =
      have_previous ? Eigen::Vector3d((truth.v_WB_W - state_.v_prev_W) / physics_dt_s_)
                    : Eigen::Vector3d::Zero();
  state_.previous_tick = tick;
  state_.v_prev_W = truth.v_WB_W;

  sample->fresh = false;
  if (!sample_due_.due(tick)) return;
  sample->tick = tick;
  sample->fresh = true;
  sample->gyro_B_radps = gyro_noise_.corrupt(truth.w_WB_B);
  sample->accel_B_mps2 = accel_noise_.corrupt(specificForce_B(truth.q_WB, a_W, g_W_));
}

}  // namespace quadsim
