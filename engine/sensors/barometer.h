// Simulated barometer: ISA pressure at the true altitude plus noise and drift, and the
// altitude that inverting the ISA formula gives for the measured pressure (DESIGN.md §4).
#pragma once

#include <cstdint>

#include "engine/core/body_state.h"
#include "engine/core/noise.h"
#include "engine/core/tick_period.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

/// International Standard Atmosphere, troposphere (ICAO Doc 7488; the constants as in the
/// PX4 Gazebo barometer plugin): p = 101325 (1 - 2.25577e-5 h)^5.25588 Pa.
namespace isa {
inline constexpr double kSeaLevelPressure_Pa = 101325.0;
inline constexpr double kSeaLevelTemperature_K = 288.15;
inline constexpr double kLapseRate_Kpm = 0.0065;
inline constexpr double kAltitudeFactor_pm = 2.25577e-5;  // lapse rate / T0
inline constexpr double kExponent = 5.25588;              // g M / (R L)

/// Pressure [Pa] at geopotential altitude h_m above mean sea level (valid below 11 km).
double pressure_Pa(double h_m);
/// Inverse of pressure_Pa: h = (1 - (p / p0)^(1 / 5.25588)) / 2.25577e-5.
double altitude_m(double pressure_Pa);
/// Temperature [K] at altitude h_m: 288.15 - 0.0065 h.
double temperature_K(double h_m);
}  // namespace isa

/// Defaults: PX4 Gazebo classic barometer (shared/reference/sensors.md, barometer row).
struct BarometerConfig {
  double rate_hz = 50;
  double noise_rms_Pa = 1.0;          // white, per sample (an RMS, not a density)
  double drift_Pa_per_s = 0;          // deterministic linear drift: + drift * t
  AxisNoiseConfig bias = {};          // optional random-walk / turn-on bias [Pa]; density unused
};

struct BaroSample : SampleStamp {
  double pressure_Pa = 0;     // measured static pressure
  double baro_alt_m = 0;      // isa::altitude_m(pressure_Pa): altitude above MSL
  double temperature_K = 0;   // ISA temperature at the true altitude (no noise)
};

class Barometer {
 public:
  /// Noise stream: prefix + "baro". True altitude is home.alt_m + p_WB.z (MSL; see
  /// geodetic.h on geoid and ellipsoid).
  Barometer(const BarometerConfig& config, const SensorContext& context);

  /// Call once per physics tick, in increasing tick order. Samples on multiples of the
  /// period (fresh = true); otherwise only clears sample->fresh.
  void update(int64_t tick, const BodyState& truth, BaroSample* sample);

  const BarometerConfig& config() const { return config_; }
  double bias_Pa() const { return noise_.bias(); }
  int64_t periodTicks() const { return period_ticks_; }

 private:
  BarometerConfig config_;
  int64_t period_ticks_;
  TickPeriod sample_due_;  // every period_ticks_
  double physics_dt_s_;
  double home_alt_m_;
  NoiseProcess1 noise_;
};

}  // namespace quadsim
