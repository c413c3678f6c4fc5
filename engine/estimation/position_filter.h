// Horizontal position and velocity (east, north) from the GPS fused with the IMU's
// world-frame horizontal acceleration (DESIGN.md §4 Estimator): one three-state Kalman
// filter per axis (p, v, acceleration error), the GPS latency handled by replay.
//
// Latency: the filter keeps, for every IMU tick of the last history_s, the acceleration
// input it used and the state and covariance after that tick's prediction. A GPS sample
// describes the truth at its measured_tick (tick - latency); the filter updates the stored
// state of that tick and re-runs the predictions of the later ticks with their stored
// inputs. For a linear filter this is exactly the filter that had received the sample
// without delay (the "filter recalculation" method; Larsen, Andersen, Ravn, Poulsen,
// "Incorporation of time delayed measurements in a discrete-time Kalman filter", CDC 1998,
// §2, discusses it as the optimal but costly choice; at 5 Hz and 120 ticks it costs little).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/estimation/axis_kalman_filter.h"
#include "engine/sensors/gps.h"

namespace quadsim {

/// Defaults: GPS sigmas a little above the default receiver's at its 10 Hz, as
/// setGpsWeights gives them (velocity 0.2 m/s/sqrt(Hz) at 10 Hz is 0.63 m/s per sample;
/// position white noise is sub-millimetre but the 60 s wander moves ~1 cm per sample, so
/// 5 cm at 5 Hz, 7 cm at 10 Hz, keeps that out of the velocity); acceleration figures cover
/// the IMU noise plus attitude error times g.
struct PositionFilterConfig {
  AxisKalmanNoise noise = {0.08, 0.02};
  double gps_pos_sigma_m = 0.05 * 1.4142135623730951;  // setGpsWeights at 10 Hz
  double gps_vel_sigma_mps = 1.1 * 0.2 * 3.1622776601683795;
  double history_s = 0.5;             // longest GPS latency the replay covers
  double initial_sigma_b_mps2 = 0.2;  // acceleration error at the first fix

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;

  /// The GPS weights for a receiver: velocity sigma = 1.1 x its velocity density x
  /// sqrt(rate) (the per-sample sigma, with a margin); position sigma 5 cm at 5 Hz, scaled by
  /// sqrt(rate / 5 Hz) so that the position information per second, and so the filter's
  /// bandwidth, is the same at any rate (the defaults above are this at 5 Hz).
  void setGpsWeights(const GpsConfig& gps);
};

class PositionFilter {
 public:
  /// Holds p_xy at initial_p_xy_m, v = 0, until the first GPS sample.
  PositionFilter(const PositionFilterConfig& config, const Eigen::Vector2d& initial_p_xy_m,
                 double physics_dt_s);

  /// One IMU tick: a_xy_W the world horizontal acceleration from the IMU (east, north),
  /// dt_s since the previous IMU tick, bias_shift added to the acceleration-error states
  /// before the prediction (the attitude filter's tilt correction moved that much of the
  /// error into the attitude; see estimator.h).
  void predict(int64_t tick, const Eigen::Vector2d& a_xy_W, double dt_s,
               const Eigen::Vector2d& bias_shift);
  /// A GPS sample of the truth at measured_tick: ENU position and velocity, east/north.
  /// Samples older than the history are dropped (counted in droppedSamples()).
  void updateGps(int64_t measured_tick, const Eigen::Vector2d& p_xy_W,
                 const Eigen::Vector2d& v_xy_W);

  bool hasFix() const { return has_fix_; }
  Eigen::Vector2d p_xy() const;
  Eigen::Vector2d v_xy() const;
  /// Estimated error of the acceleration input, a_in - a_true (east, north) [m/s^2].
  Eigen::Vector2d accelError_xy() const;
  int droppedSamples() const { return dropped_; }

 private:
  struct Entry {
    int64_t tick = 0;
    Eigen::Vector2d a_xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    double dt_s = 0;
    AxisKalmanFilter kf[2];  // after this tick's prediction
  };
  void step(const Entry& previous, Entry* e) const;
  // history_ as a ring: entry k (0 = oldest) of count_ entries.
  Entry& entry(size_t k) {
    const size_t i = head_ + k;
    return history_[i < history_.size() ? i : i - history_.size()];
  }
  const Entry& newest() const {
    const size_t i = head_ + count_ - 1;
    return history_[i < history_.size() ? i : i - history_.size()];
  }

  PositionFilterConfig config_;
  Eigen::Vector2d initial_p_xy_m_;
  int64_t history_ticks_;
  bool has_fix_ = false;
  int dropped_ = 0;
  AxisKalmanFilter held_[2];  // state before the first fix
  // The stored ticks, oldest first, in a ring sized for the history (no allocation per tick;
  // it grows only if ticks come closer than the physics dt said).
  std::vector<Entry> history_;
  size_t head_ = 0;
  size_t count_ = 0;
};

}  // namespace quadsim
