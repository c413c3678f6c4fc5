// Height above home and vertical speed from the barometer fused with the IMU's vertical
// acceleration (DESIGN.md §4 Estimator): a three-state Kalman filter (z, vz, accel error)
// whose input is the world-frame vertical acceleration a_z = (R_WB f_B)_z - g, and whose
// measurement is the baro height above home with its start-up offset removed.
#pragma once

#include <cstdint>

#include "engine/estimation/axis_kalman_filter.h"

namespace quadsim {

/// Defaults: baro sigma from the default barometer (1 Pa RMS at ~12 Pa/m near sea level is
/// 0.085 m, rounded up); the acceleration figures cover the IMU noise (4e-3 m/s^2/sqrt(Hz))
/// plus the attitude error's share of g.
struct AltitudeFilterConfig {
  AxisKalmanNoise noise = {0.05, 0.005};
  double baro_sigma_m = 0.1;
  // Baro samples averaged at start-up to find the offset between the baro height and the
  // initial height (the vehicle must be at rest meanwhile); 10 = 0.2 s at 50 Hz.
  int startup_baro_samples = 10;
  double initial_sigma_b_mps2 = 0.3;  // turn-on accel bias (ADIS16448 sigma 0.196, rounded up)

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

class AltitudeFilter {
 public:
  /// initial_height_m: the height above home the estimate starts at (CoM at rest).
  AltitudeFilter(const AltitudeFilterConfig& config, double initial_height_m);

  /// a_z_mps2: world vertical acceleration from the IMU (specific force rotated to W,
  /// gravity added back). Until the baro offset is known the height is held.
  void predict(double a_z_mps2, double dt_s);
  /// h_m: baro_alt_m - home.alt_m (height above home, uncorrected).
  void updateBaro(double h_m);

  bool ready() const { return startup_count_ >= config_.startup_baro_samples; }
  double z_m() const { return kf_.p(); }
  double vz_mps() const { return kf_.v(); }
  double accelError_mps2() const { return kf_.b(); }  // a_in - a_true
  double baroOffset_m() const { return baro_offset_m_; }
  const AxisKalmanFilter& kalman() const { return kf_; }

 private:
  AltitudeFilterConfig config_;
  double initial_height_m_;
  AxisKalmanFilter kf_;
  int startup_count_ = 0;
  double startup_sum_m_ = 0;
  double baro_offset_m_ = 0;  // baro height - true height, removed from every sample
};

}  // namespace quadsim
