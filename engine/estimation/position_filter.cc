#include "engine/estimation/position_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"

namespace quadsim {
namespace {
void require(bool ok, const char* field, double value, const char* what) {
  requireSetting(ok, "PositionFilterConfig.", field, value, what);
}
}  // namespace

void PositionFilterConfig::validate() const {
  require(noise.accel_noise_mps2_rthz > 0, "noise.accel_noise_mps2_rthz",
          noise.accel_noise_mps2_rthz, "> 0");
  require(noise.bias_rw_mps3_rthz >= 0, "noise.bias_rw_mps3_rthz", noise.bias_rw_mps3_rthz,
          ">= 0");
  require(gps_pos_sigma_m > 0, "gps_pos_sigma_m", gps_pos_sigma_m, "> 0");
  require(gps_vel_sigma_mps > 0, "gps_vel_sigma_mps", gps_vel_sigma_mps, "> 0");
  require(history_s > 0, "history_s", history_s, "> 0");
  require(initial_sigma_b_mps2 >= 0, "initial_sigma_b_mps2", initial_sigma_b_mps2, ">= 0");
}

void PositionFilterConfig::setGpsWeights(const GpsConfig& gps) {
  constexpr double kRefRate_hz = 5.0;
  constexpr double kPosSigmaAtRef_m = 0.05;
  gps_pos_sigma_m = kPosSigmaAtRef_m * std::sqrt(gps.rate_hz / kRefRate_hz);
  const double vel_density = std::max(gps.vel_xy.density_per_rthz, 1e-3);
  gps_vel_sigma_mps = 1.1 * vel_density * std::sqrt(gps.rate_hz);
}

PositionFilter::PositionFilter(const PositionFilterConfig& config,
                               const Eigen::Vector2d& initial_p_xy_m, double physics_dt_s)
    : config_(config),
      initial_p_xy_m_(initial_p_xy_m),
      history_ticks_(static_cast<int64_t>(std::ceil(config.history_s / physics_dt_s))) {
  config_.validate();
  for (int i = 0; i < 2; ++i) held_[i].reset(initial_p_xy_m(i), 0, 0, 0, 0, 0);
  history_.resize(static_cast<size_t>(history_ticks_) + 2);
}

void PositionFilter::step(const Entry& previous, Entry* e) const {
  for (int i = 0; i < 2; ++i) {
    e->kf[i] = previous.kf[i];
    e->kf[i].shiftBias(e->shift(i));
    e->kf[i].predict(e->a_xy(i), e->dt_s, config_.noise);
  }
}

void PositionFilter::predict(int64_t tick, const Eigen::Vector2d& a_xy_W, double dt_s,
                             const Eigen::Vector2d& bias_shift) {
  Entry e;
  e.tick = tick;
  e.a_xy = a_xy_W;
  e.shift = bias_shift;
  e.dt_s = dt_s;
  if (!has_fix_ || count_ == 0) {
    e.kf[0] = held_[0];
    e.kf[1] = held_[1];
  } else {
    step(newest(), &e);
  }
  if (count_ == history_.size()) {
    // Full (ticks closer than the physics dt): unroll the ring into one twice its size.
    std::vector<Entry> grown(2 * history_.size());
    for (size_t k = 0; k < count_; ++k) grown[k] = entry(k);
    history_ = std::move(grown);
    head_ = 0;
  }
  entry(count_) = e;
  ++count_;
  while (count_ > 0 && entry(0).tick < tick - history_ticks_) {
    head_ = head_ + 1 < history_.size() ? head_ + 1 : 0;
    --count_;
  }
}

void PositionFilter::updateGps(int64_t measured_tick, const Eigen::Vector2d& p_xy_W,
                               const Eigen::Vector2d& v_xy_W) {
  // The last stored tick at or before the measurement.
  size_t k = count_;
  while (k > 0 && entry(k - 1).tick > measured_tick) --k;
  if (k == 0) {
    ++dropped_;
    return;
  }
  --k;
  for (int i = 0; i < 2; ++i) {
    AxisKalmanFilter& kf = entry(k).kf[i];
    if (!has_fix_) {
      kf.reset(p_xy_W(i), v_xy_W(i), 0, config_.gps_pos_sigma_m, config_.gps_vel_sigma_mps,
               config_.initial_sigma_b_mps2);
    } else {
      kf.updatePosition(p_xy_W(i), config_.gps_pos_sigma_m);
      kf.updateVelocity(v_xy_W(i), config_.gps_vel_sigma_mps);
    }
  }
  has_fix_ = true;
  // Replay the later ticks with their stored inputs.
  for (size_t next = k + 1; next < count_; ++next) step(entry(next - 1), &entry(next));
}

Eigen::Vector2d PositionFilter::p_xy() const {
  if (count_ == 0) return {held_[0].p(), held_[1].p()};
  return {newest().kf[0].p(), newest().kf[1].p()};
}

Eigen::Vector2d PositionFilter::v_xy() const {
  if (count_ == 0) return {held_[0].v(), held_[1].v()};
  return {newest().kf[0].v(), newest().kf[1].v()};
}

Eigen::Vector2d PositionFilter::accelError_xy() const {
  if (!has_fix_ || count_ == 0) return Eigen::Vector2d::Zero();
  return {newest().kf[0].b(), newest().kf[1].b()};
}

}  // namespace quadsim
