// The sensor suite of one vehicle: IMU, barometer, magnetometer and GPS, each at its own
// rate with its own noise streams, sampled through one call per physics tick
// (DESIGN.md §2 step 3, §4). Faults corrupt the samples afterwards, where they are used.
#pragma once

#include <cstdint>

#include "engine/core/body_state.h"
#include "engine/sensors/barometer.h"
#include "engine/sensors/gps.h"
#include "engine/sensors/imu.h"
#include "engine/sensors/magnetometer.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

struct SensorsConfig {
  ImuConfig imu;
  BarometerConfig baro;
  MagnetometerConfig mag;
  GpsConfig gps;
};

/// The latest sample of every sensor; each carries its own tick and a fresh flag that is
/// true only right after the update() that produced it.
struct SensorSamples {
  ImuSample imu;
  BaroSample baro;
  MagSample mag;
  GpsSample gps;
};

class Sensors {
 public:
  /// Validates every config (InputError naming sensors.<sensor>.<field>). Noise streams
  /// are context.name_prefix + "imu.gyro", "imu.accel", "baro", "mag", "gps.pos", "gps.vel".
  Sensors(const SensorsConfig& config, const SensorContext& context);

  /// Call at every physics tick, in increasing order, with the true state after the step
  /// of that tick; call it at tick 0 with the initial state too, so the accelerometer has
  /// the previous velocity and the GPS history starts then. Returns the latest samples.
  const SensorSamples& update(int64_t tick, const BodyState& truth);

  const SensorSamples& latest() const { return samples_; }
  const Imu& imu() const { return imu_; }
  const Barometer& baro() const { return baro_; }
  const Magnetometer& mag() const { return mag_; }
  const Gps& gps() const { return gps_; }

 private:
  Imu imu_;
  Barometer baro_;
  Magnetometer mag_;
  Gps gps_;
  SensorSamples samples_;
};

}  // namespace quadsim
