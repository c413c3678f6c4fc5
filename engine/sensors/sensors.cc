#include "engine/sensors/sensors.h"

namespace quadsim {

Sensors::Sensors(const SensorsConfig& config, const SensorContext& context)
    : imu_(config.imu, context),
      baro_(config.baro, context),
      mag_(config.mag, context),
      gps_(config.gps, context) {}

const SensorSamples& Sensors::update(int64_t tick, const BodyState& truth) {
  imu_.update(tick, truth, &samples_.imu);
  baro_.update(tick, truth, &samples_.baro);
  mag_.update(tick, truth, &samples_.mag);
  gps_.update(tick, truth, &samples_.gps);
  return samples_;
}

}  // namespace quadsim
