// What every sensor model needs to know about the run it is in: the physics rate its own
// rate must divide, the scenario seed its noise streams derive from, home and gravity
// (DESIGN.md §2, §4). Also the validation shared by the sensor configs.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/geodetic.h"
#include "engine/core/noise.h"

namespace quadsim {

struct SensorContext {
  double physics_rate_hz = 1000;
  uint64_t scenario_seed = 0;
  GeodeticPoint home = kKsfoHome;
  double gravity_mps2 = 9.80665;  // along -z of W (ENU)
  // Prepended to every noise stream name ("imu.gyro" becomes prefix + "imu.gyro"), so two
  // vehicles in one run draw different streams; empty for a single vehicle.
  std::string name_prefix;
  // File named in validation messages (the scenario the sensor figures came from).
  std::string config_file = "sensors";

  double dt_s() const { return 1.0 / physics_rate_hz; }
};

/// Physics ticks between two samples at rate_hz; throws InputError naming `key` unless
/// rate_hz > 0 divides physics_rate_hz exactly (to 1e-9 of a tick).
int64_t samplePeriodTicks(const SensorContext& ctx, double rate_hz, const std::string& key);

/// Throws InputError naming `key` unless every figure is finite and >= 0.
void validateNoise(const SensorContext& ctx, const AxisNoiseConfig& c, const std::string& key);
void validateNoise(const SensorContext& ctx, const NoiseConfig3& c, const std::string& key);

/// Throws InputError naming `key` unless value is finite and >= 0.
void validateNonNegative(const SensorContext& ctx, double value, const std::string& key);
/// Throws InputError naming `key` unless value is finite.
void validateFinite(const SensorContext& ctx, double value, const std::string& key);

/// Time stamp of a sample: the physics tick it belongs to (t = tick * dt) and whether it
/// was produced at the latest update() call.
struct SampleStamp {
  int64_t tick = -1;   // -1: no sample yet
  bool fresh = false;  // true only on the update() call that produced it
};

}  // namespace quadsim
