#include "engine/estimation/estimator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"

namespace quadsim {

void EstimatorConfig::validate() const {
  if (!(startup_s >= 0) || !std::isfinite(startup_s)) {
    std::string msg("EstimatorConfig.startup_s: expected >= 0, got ");
    msg.append(std::to_string(startup_s));
    throw std::invalid_argument(msg);
  }
  if (!initial_p_WB.allFinite())
    throw std::invalid_argument("EstimatorConfig.initial_p_WB: expected finite values");
  attitude.validate();
  altitude.validate();
  position.validate();
}

Estimator::Estimator(const EstimatorConfig& config, const SensorContext& context,
                     const MagneticFieldConfig& field)
    : config_(config),
      dt_s_(context.dt_s()),
      gravity_mps2_(context.gravity_mps2),
      frame_(context.home),
      attitude_(config.attitude, earthField_W_gauss(field), context.gravity_mps2),
      altitude_(config.altitude, config.initial_p_WB.z()),
      position_(config.position, config.initial_p_WB.head<2>(), context.dt_s()) {
  config_.validate();
}

void Estimator::update(const SensorSamples& s) {
  if (s.mag.fresh) {
    last_mag_B_ = s.mag.mag_B_gauss;
    if (!startup_done_) {
      sum_mag_B_ += s.mag.mag_B_gauss;
      ++n_mag_;
    }
  }
  if (s.imu.fresh) updateImu(s.imu);
  if (!initialised_) return;

  // Magnetometer: yaw correction at the magnetometer's own rate.
  if (s.mag.fresh && startup_done_) {
    if (last_mag_tick_ >= 0)
      attitude_.updateMag(static_cast<double>(s.mag.tick - last_mag_tick_) * dt_s_,
                          s.mag.mag_B_gauss);
    last_mag_tick_ = s.mag.tick;
  }
  // Barometer: height above home.
  if (s.baro.fresh) altitude_.updateBaro(s.baro.baro_alt_m - frame_.home().alt_m);
  // GPS: geodetic -> ENU about home, NED velocity -> ENU, applied at its measured tick.
  if (s.gps.fresh && s.gps.fix == GpsFix::k3d) {
    const Eigen::Vector3d p_W = frame_.enuFromGeodetic(s.gps.position);
    const Eigen::Vector3d v_W = enuFromNed(s.gps.vel_NED_mps);
    position_.updateGps(s.gps.measured_tick, p_W.head<2>(), v_W.head<2>());
  }
}

void Estimator::updateImu(const ImuSample& imu) {
  const Eigen::Vector3d& f_B = imu.accel_B_mps2;
  last_gyro_B_ = imu.gyro_B_radps;
  if (!initialised_ && in_flight_start_) {
    initialised_ = true;
    first_tick_ = imu.tick;
    last_imu_tick_ = imu.tick;
  } else if (!initialised_) {
    // First samples: attitude from accel + mag (without a mag sample yet, a field along
    // the reference heading, i.e. yaw 0), gyro bias 0 until the start-up means are known.
    const Eigen::Vector3d& m_ref = attitude_.referenceField_W_gauss();
    const Eigen::Vector3d m_B =
        n_mag_ > 0 ? last_mag_B_ : Eigen::Vector3d(m_ref.x(), m_ref.y(), 0);
    attitude_.initialise(f_B, m_B, Eigen::Vector3d::Zero());
    initialised_ = true;
    first_tick_ = imu.tick;
    last_imu_tick_ = imu.tick;
  }
  const double dt = static_cast<double>(imu.tick - last_imu_tick_) * dt_s_;
  last_imu_tick_ = imu.tick;

  if (!startup_done_) {
    sum_gyro_B_ += imu.gyro_B_radps;
    sum_accel_B_ += f_B;
    ++n_imu_;
    if (static_cast<double>(imu.tick - first_tick_) * dt_s_ + 1e-9 >= config_.startup_s &&
        n_mag_ > 0) {
      const Eigen::Vector3d f_mean = sum_accel_B_ / n_imu_;
      if (config_.level_at_start) attitude_.setAccelBias(f_mean);
      attitude_.initialise(f_mean, sum_mag_B_ / n_mag_, sum_gyro_B_ / n_imu_);
      startup_done_ = true;
    }
  }

  // Attitude, aided by the position filter's acceleration error once it has a fix.
  const Eigen::Vector2d v_xy = position_.v_xy();
  const Eigen::Vector3d v_B =
      attitude_.q_WB().conjugate() * Eigen::Vector3d(v_xy.x(), v_xy.y(), altitude_.vz_mps());
  Eigen::Vector3d phi_W = Eigen::Vector3d::Zero();
  if (dt > 0) {
    Eigen::Vector3d a_err_W(0, 0, 0);
    const bool aided = config_.gps_aided_attitude && position_.hasFix();
    if (aided) a_err_W.head<2>() = position_.accelError_xy();
    phi_W = attitude_.updateImu(dt, imu.gyro_B_radps, f_B, aided ? &a_err_W : nullptr, v_B);
  }

  // World acceleration a_W = R_WB (f_B - b_a) + g_W, and the share of the tilt correction
  // to move out of the position filter's error states.
  const Eigen::Vector3d s_W = attitude_.q_WB() * attitude_.correctedSpecificForce_B(f_B);
  const Eigen::Vector3d a_W = s_W - Eigen::Vector3d(0, 0, gravity_mps2_);
  const Eigen::Vector3d shift_W = phi_W.cross(s_W);
  if (dt > 0 && startup_done_) {
    altitude_.predict(a_W.z(), dt);
    position_.predict(imu.tick, a_W.head<2>(), dt, shift_W.head<2>());
  } else {
    position_.predict(imu.tick, Eigen::Vector2d::Zero(), dt, Eigen::Vector2d::Zero());
  }
}

void Estimator::startInFlight(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& gyro_bias_B,
                              const Eigen::Vector3d& accel_bias_B) {
  QUADSIM_DEMAND(!initialised_);
  attitude_.setState(q_WB, gyro_bias_B);
  attitude_.setAccelBias(accel_bias_B);
  in_flight_start_ = true;
  startup_done_ = true;
}

Estimate Estimator::estimate() const {
  Estimate e;
  e.p_WB.head<2>() = position_.p_xy();
  e.p_WB.z() = altitude_.z_m();
  e.v_WB_W.head<2>() = position_.v_xy();
  e.v_WB_W.z() = altitude_.vz_mps();
  e.q_WB = attitude_.q_WB();
  e.w_WB_B = last_gyro_B_ - attitude_.gyroBias_B();
  return e;
}

}  // namespace quadsim
