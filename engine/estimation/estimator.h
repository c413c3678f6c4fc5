// The built-in state estimator (DESIGN.md §2 step 4, §4 Estimator): turns the simulated
// sensor samples into the Estimate the flight controller flies on, never the truth.
//
//   attitude  AttitudeFilter (attitude_filter.h): Mahony complementary filter, gyro bias,
//             accel roll/pitch (GPS-aided once the position filter has a fix), mag yaw;
//   altitude  AltitudeFilter (altitude_filter.h): baro height + IMU vertical acceleration;
//   position  PositionFilter (position_filter.h): GPS (geodetic -> ENU through
//             LocalEnuFrame, NED velocity -> ENU) + IMU horizontal acceleration, the GPS
//             latency handled by replay.
//
// Coupling: the world acceleration fed to the position/altitude filters is
// a_W = R_WB (f_B - b_a) + g_W. With a fix, the position filter's estimated horizontal error
// of that acceleration is what the attitude filter's accelerometer term corrects (a tilt
// error d shows as g x d there). Each tilt correction phi_W moves the matching share,
// phi_W x R_WB (f_B - b_a), from the position filter's error states into the attitude, so
// the same error is never corrected twice (the reset step of an error-state filter).
//
// Start-up: the vehicle must be at rest for startup_s. The attitude starts from the first
// accel + mag samples; at the end of the window it is re-initialised from their means, the
// gyro bias is set to the mean gyro reading and (level_at_start) the accelerometer's body
// x, y bias to the mean horizontal specific force. The baro offset comes from its first
// samples (altitude_filter.h). Before the first GPS sample the horizontal position is held
// at initial_p_WB.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "engine/core/geodetic.h"
#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/attitude_filter.h"
#include "engine/estimation/estimate.h"
#include "engine/estimation/position_filter.h"
#include "engine/sensors/magnetometer.h"
#include "engine/sensors/sensor_context.h"
#include "engine/sensors/sensors.h"

namespace quadsim {

struct EstimatorConfig {
  AttitudeFilterConfig attitude;
  AltitudeFilterConfig altitude;
  PositionFilterConfig position;
  double startup_s = 0.5;  // at rest: gyro bias and initial attitude averaged over it
  // The vehicle starts level (on flat ground): the mean horizontal specific force during
  // start-up is taken as accelerometer bias, like a pre-flight level calibration.
  bool level_at_start = true;
  // Estimate at start: CoM position in W; its z is the height the baro offset refers to
  // (for a vehicle at rest on the ground, its CoM rest height).
  Eigen::Vector3d initial_p_WB = Eigen::Vector3d::Zero();
  bool gps_aided_attitude = true;  // use the GPS-observed acceleration in the tilt correction

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

class Estimator {
 public:
  /// context: physics rate (dt), home (the ENU origin of the GPS conversion and baro datum)
  /// and gravity; field: the magnetometer's reference field (MagnetometerConfig::field).
  Estimator(const EstimatorConfig& config, const SensorContext& context,
            const MagneticFieldConfig& field);

  /// Call every physics tick, right after Sensors::update, with its samples. Uses only
  /// samples whose fresh flag is set.
  void update(const SensorSamples& s);

  Estimate estimate() const;

  /// Starts as an estimator that has converged in flight (a vehicle that starts in the air):
  /// attitude and gyro and accelerometer biases as given, no start-up calibration. Call
  /// before the first update(). Position and height start at the configured initial
  /// position; the barometer's offset is still taken from its first samples.
  void startInFlight(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& gyro_bias_B,
                     const Eigen::Vector3d& accel_bias_B);

  const EstimatorConfig& config() const { return config_; }
  const AttitudeFilter& attitude() const { return attitude_; }
  const AltitudeFilter& altitude() const { return altitude_; }
  const PositionFilter& position() const { return position_; }
  bool initialised() const { return initialised_; }
  bool startupDone() const { return startup_done_; }

 private:
  void updateImu(const ImuSample& imu);

  EstimatorConfig config_;
  double dt_s_;
  double gravity_mps2_;
  LocalEnuFrame frame_;
  AttitudeFilter attitude_;
  AltitudeFilter altitude_;
  PositionFilter position_;

  // State.
  bool initialised_ = false;
  bool startup_done_ = false;
  bool in_flight_start_ = false;  // startInFlight(): no start-up calibration
  int64_t first_tick_ = -1;
  int64_t last_imu_tick_ = -1;
  int64_t last_mag_tick_ = -1;
  Eigen::Vector3d last_gyro_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_mag_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_gyro_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_accel_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_mag_B_ = Eigen::Vector3d::Zero();
  int n_imu_ = 0;
  int n_mag_ = 0;
};

}  // namespace quadsim
