// Simulated IMU: three-axis gyro and accelerometer at the CoM, aligned with body FLU
// (DESIGN.md §4). Gyro = w_WB_B + bias + noise; accelerometer = specific force
// f_B = R_WB^T (a_W - g_W) + bias + noise, with a_W the mean acceleration over the last
// physics step, (v_k - v_{k-1}) / dt, so contact forces count: at rest it reads +g on z,
// in free fall 0.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "engine/core/body_state.h"
#include "engine/core/noise.h"
#include "engine/core/tick_period.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

/// Defaults: ADIS16448-class figures as RotorS / Pegasus use them
/// (shared/reference/sensors.md, IMU row).
struct ImuConfig {
  double rate_hz = 1000;
  // rad/s: noise 3.3948e-4 rad/s/sqrt(Hz), bias random walk 3.8785e-5 rad/s^2/sqrt(Hz),
  // correlation 1000 s, turn-on bias sigma 8.7e-3 rad/s.
  NoiseConfig3 gyro = NoiseConfig3::uniform({3.3948e-4, 3.8785e-5, 1000.0, 8.7e-3});
  // m/s^2: noise 4.0e-3 m/s^2/sqrt(Hz), bias random walk 6.0e-3 m/s^3/sqrt(Hz),
  // correlation 300 s, turn-on bias sigma 0.196 m/s^2.
  NoiseConfig3 accel = NoiseConfig3::uniform({4.0e-3, 6.0e-3, 300.0, 0.196});
};

struct ImuSample : SampleStamp {
  Eigen::Vector3d gyro_B_radps = Eigen::Vector3d::Zero();  // body rates, FLU
  Eigen::Vector3d accel_B_mps2 = Eigen::Vector3d::Zero();  // specific force, FLU
};

/// What the IMU carries between ticks besides its noise processes.
struct ImuState {
  int64_t previous_tick = -1;                          // tick of v_prev_W (-1: none)
  Eigen::Vector3d v_prev_W = Eigen::Vector3d::Zero();  // true CoM velocity at previous_tick
};

/// Specific force in body axes: R_WB^T (a_W - g_W).
Eigen::Vector3d specificForce_B(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& a_W,
                                const Eigen::Vector3d& g_W);

class Imu {
 public:
  /// Noise streams: prefix + "imu.gyro" and prefix + "imu.accel". Throws InputError on a
  /// rate that does not divide the physics rate or a negative figure.
  Imu(const ImuConfig& config, const SensorContext& context);

  /// Call once per physics tick, in increasing tick order, with the true state after that
  /// tick's step. Writes `sample` (fresh = true) on ticks that are multiples of the sample
  /// period; otherwise only sets sample->fresh = false. When the previous tick was not seen
  /// (the first call), a_W is taken as 0.
  void update(int64_t tick, const BodyState& truth, ImuSample* sample);

  const ImuConfig& config() const { return config_; }
  const ImuState& state() const { return state_; }
  const NoiseProcess3& gyroNoise() const { return gyro_noise_; }
  const NoiseProcess3& accelNoise() const { return accel_noise_; }
  int64_t periodTicks() const { return period_ticks_; }

 private:
  ImuConfig config_;
  int64_t period_ticks_;
  TickPeriod sample_due_;  // every period_ticks_
  double physics_dt_s_;
  Eigen::Vector3d g_W_;
  NoiseProcess3 gyro_noise_;
  NoiseProcess3 accel_noise_;
  ImuState state_;
};

}  // namespace quadsim
