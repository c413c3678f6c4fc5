// Simulated GPS receiver: geodetic position (through geodetic.h, the one conversion
// module), NED velocity and fix state, at its own rate and with a fixed latency
// (DESIGN.md §4). The latency is a ring buffer of the true state keyed by integer tick:
// the sample delivered at tick t describes the truth at tick t - latency_ticks.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/core/body_state.h"
#include "engine/core/geodetic.h"
#include "engine/core/noise.h"
#include "engine/core/tick_period.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

/// Defaults: PX4 Gazebo classic iris GPS (shared/reference/sensors.md, GPS row): 120 ms
/// latency, white position noise (density xy 2e-4, z 4e-4 m/sqrt(Hz)), velocity noise
/// density xy 0.2, z 0.4 m/s/sqrt(Hz), a position bias with 60 s correlation. The page's bias
/// random walk (xy 2.0, z 4.0 m/s/sqrt(Hz)) taken at face value with this discretisation
/// (noise.h, biasStep: stationary sigma rw sqrt(tau / 2)) wanders 11 m horizontally and 22 m
/// vertically, far beyond any real receiver; quadsim's default is assumed instead: xy 0.02,
/// z 0.04, a stationary wander of 0.11 m and 0.22 m (a good single-band receiver over
/// minutes). Raise pos_*.random_walk_per_s_rthz to model a poorer one.
/// Rate: DESIGN.md §2's 10 Hz (the reference receiver runs at 5 Hz; either is allowed). The
/// velocity noise is a density, so its per-sample sigma grows with the rate; the
/// estimator's GPS weights follow it (PositionFilterConfig::setGpsWeights).
struct GpsConfig {
  double rate_hz = 10;      // 5..10 Hz
  double latency_s = 0.120; // whole number of physics ticks
  AxisNoiseConfig pos_xy = {2e-4, 0.02, 60.0, 0.0};  // east and north [m]
  AxisNoiseConfig pos_z = {4e-4, 0.04, 60.0, 0.0};   // up [m]
  AxisNoiseConfig vel_xy = {0.2, 0.0, 0.0, 0.0};    // [m/s]
  AxisNoiseConfig vel_z = {0.4, 0.0, 0.0, 0.0};
  double eph_m = 1.0;  // accuracy the receiver reports (PX4 SITL GPS reports 1.0 m)
  double epv_m = 1.0;
};

inline constexpr double kGpsMinRate_hz = 5;
inline constexpr double kGpsMaxRate_hz = 10;

enum class GpsFix { kNone = 0, k3d = 3 };  // values as MAVLink GPS_FIX_TYPE

struct GpsSample : SampleStamp {
  int64_t measured_tick = -1;  // tick of the truth it describes: tick - latency_ticks
  GpsFix fix = GpsFix::kNone;
  GeodeticPoint position;      // lat_deg, lon_deg, alt_m
  Eigen::Vector3d vel_NED_mps = Eigen::Vector3d::Zero();
  double eph_m = 0;
  double epv_m = 0;
};

/// One stored true state.
struct GpsHistoryEntry {
  int64_t tick = -1;  // -1: empty slot
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();
};

class Gps {
 public:
  /// Noise streams: prefix + "gps.pos" (ENU metres) and prefix + "gps.vel" (ENU m/s).
  /// Throws InputError on a rate outside 5..10 Hz or not dividing the physics rate, or a
  /// latency that is negative or not a whole number of ticks.
  Gps(const GpsConfig& config, const SensorContext& context);

  /// Call once per physics tick, in increasing tick order. Records the truth, and on
  /// multiples of the period delivers the sample of tick - latency_ticks (fresh = true,
  /// fix 3D). Until that tick has been recorded (the first latency after start) it delivers
  /// nothing and the sample keeps fix kNone.
  void update(int64_t tick, const BodyState& truth, GpsSample* sample);

  const GpsConfig& config() const { return config_; }
  int64_t periodTicks() const { return period_ticks_; }
  int64_t latencyTicks() const { return latency_ticks_; }
  const LocalEnuFrame& frame() const { return frame_; }
  const NoiseProcess3& positionNoise() const { return pos_noise_; }

 private:
  GpsConfig config_;
  int64_t period_ticks_;
  TickPeriod sample_due_;  // every period_ticks_
  int64_t latency_ticks_;
  LocalEnuFrame frame_;
  NoiseProcess3 pos_noise_;
  NoiseProcess3 vel_noise_;
  std::vector<GpsHistoryEntry> history_;  // slot tick % size
  int64_t last_tick_ = -1;
};

}  // namespace quadsim
