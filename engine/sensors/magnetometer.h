// Simulated three-axis magnetometer: the Earth's field at home, rotated into body FLU, in
// gauss, plus noise and a correlated bias (DESIGN.md §4).
//
// Field model: a fixed field per home, given in the config as declination, inclination and
// total intensity (what a WMM/IGRF calculator prints for the site). Over the few kilometres
// a scenario covers, the real field changes by far less than the sensor noise, so a
// constant world field is as good as a global model there, while a dipole would be off
// by degrees in declination (at KSFO a centred dipole with the IGRF-13 2020 pole at
// 80.65 N, 72.68 W gives 9.8 deg E against 13 deg E), an error an attitude filter's
// heading would inherit. The defaults
// are for KSFO: declination 13 deg E, inclination 61 deg (down), 0.49 gauss (WMM 2020,
// rounded).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "engine/core/body_state.h"
#include "engine/core/noise.h"
#include "engine/core/tick_period.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

/// The Earth's field at home.
struct MagneticFieldConfig {
  double declination_deg = 13.0;  // magnetic north east of true north
  double inclination_deg = 61.0;  // dip below the horizontal (northern hemisphere > 0)
  double strength_gauss = 0.49;   // total intensity
};

/// The field in W (ENU) [gauss]: horizontal part H = B cos(I) toward magnetic north,
/// i.e. east H sin(D), north H cos(D); vertical part -B sin(I) (down for I > 0).
Eigen::Vector3d earthField_W_gauss(const MagneticFieldConfig& field);

/// Defaults: PX4 Gazebo classic magnetometer (shared/reference/sensors.md, magnetometer row):
/// 100 Hz, noise 4e-4 gauss/sqrt(Hz), bias random walk 6.4e-6 gauss/s/sqrt(Hz), bias
/// correlation 600 s; no turn-on bias (the page gives none).
struct MagnetometerConfig {
  double rate_hz = 100;
  MagneticFieldConfig field;
  NoiseConfig3 noise = NoiseConfig3::uniform({4e-4, 6.4e-6, 600.0, 0.0});  // gauss
};

struct MagSample : SampleStamp {
  Eigen::Vector3d mag_B_gauss = Eigen::Vector3d::Zero();  // body FLU
};

class Magnetometer {
 public:
  /// Noise stream: prefix + "mag".
  Magnetometer(const MagnetometerConfig& config, const SensorContext& context);

  /// Call once per physics tick, in increasing tick order. Samples on multiples of the
  /// period (fresh = true); otherwise only clears sample->fresh.
  void update(int64_t tick, const BodyState& truth, MagSample* sample);

  const MagnetometerConfig& config() const { return config_; }
  const Eigen::Vector3d& field_W_gauss() const { return field_W_gauss_; }
  const NoiseProcess3& noise() const { return noise_; }
  int64_t periodTicks() const { return period_ticks_; }

 private:
  MagnetometerConfig config_;
  int64_t period_ticks_;
  TickPeriod sample_due_;  // every period_ticks_
  Eigen::Vector3d field_W_gauss_;
  NoiseProcess3 noise_;
};

}  // namespace quadsim
