#include "engine/estimation/altitude_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"

namespace quadsim {
namespace {
void require(bool ok, const char* field, double value, const char* what) {
  requireSetting(ok, "AltitudeFilterConfig.", field, value, what);
}
}  // namespace

void AltitudeFilterConfig::validate() const {
  require(noise.accel_noise_mps2_rthz > 0, "noise.accel_noise_mps2_rthz",
          noise.accel_noise_mps2_rthz, "> 0");
  require(noise.bias_rw_mps3_rthz >= 0, "noise.bias_rw_mps3_rthz", noise.bias_rw_mps3_rthz,
          ">= 0");
  require(baro_sigma_m > 0, "baro_sigma_m", baro_sigma_m, "> 0");
  require(startup_baro_samples >= 1, "startup_baro_samples", startup_baro_samples, ">= 1");
  require(initial_sigma_b_mps2 >= 0, "initial_sigma_b_mps2", initial_sigma_b_mps2, ">= 0");
}

AltitudeFilter::AltitudeFilter(const AltitudeFilterConfig& config, double initial_height_m)
    : config_(config), initial_height_m_(initial_height_m) {
  config_.validate();
  kf_.reset(initial_height_m, 0, 0, 0.01, 0.01, config_.initial_sigma_b_mps2);
}

void AltitudeFilter::predict(double a_z_mps2, double dt_s) {
  if (!ready()) return;  // at rest during start-up: hold the initial height
  kf_.predict(a_z_mps2, dt_s, config_.noise);
}

void AltitudeFilter::updateBaro(double h_m) {
  if (!ready()) {
    // Start-up: average the first samples; their mean minus the initial height is the
    // offset (baro bias, and the geoid/ISA datum) removed from every later sample.
    startup_sum_m_ += h_m;
    ++startup_count_;
    if (ready())
      baro_offset_m_ = startup_sum_m_ / startup_count_ - initial_height_m_;
    return;
  }
  kf_.updatePosition(h_m - baro_offset_m_, config_.baro_sigma_m);
}

}  // namespace quadsim
