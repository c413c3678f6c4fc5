#include "engine/control/pd_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"
#include "engine/core/euler.h"

namespace quadsim {
namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  requireSetting(ok, "pd controller: ", field, value, expected);
}

double wrapPi(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

void PdConfig::validate() const {
  require(rate_hz > 0, "rate_hz", rate_hz, "> 0");
  require(tilt_compensation_min > 0 && tilt_compensation_min <= 1, "tilt_compensation_min",
          tilt_compensation_min, "in (0, 1]");
  require(angle_max_rad > 0 && angle_max_rad < degToRad(80), "angle_max_rad", angle_max_rad,
          "in (0, 80 deg)");
  require(gravity_mps2 > 0, "gravity_mps2", gravity_mps2, "> 0");
  require(climb_max_mps > 0, "climb_max_mps", climb_max_mps, "> 0");
  require(descent_max_mps > 0, "descent_max_mps", descent_max_mps, "> 0");
  require(speed_max_mps > 0, "speed_max_mps", speed_max_mps, "> 0");
  require(vz_kp_Nspm >= 0, "vz_kp_Nspm", vz_kp_Nspm, ">= 0");
  require(vz_kd_Ns2pm >= 0, "vz_kd_Ns2pm", vz_kd_Ns2pm, ">= 0");
  require(roll_kp_Nmprad >= 0, "roll_kp_Nmprad", roll_kp_Nmprad, ">= 0");
  require(roll_kd_Nmsprad >= 0, "roll_kd_Nmsprad", roll_kd_Nmsprad, ">= 0");
  require(pitch_kp_Nmprad >= 0, "pitch_kp_Nmprad", pitch_kp_Nmprad, ">= 0");
  require(pitch_kd_Nmsprad >= 0, "pitch_kd_Nmsprad", pitch_kd_Nmsprad, ">= 0");
  require(yaw_kp_Nmprad >= 0, "yaw_kp_Nmprad", yaw_kp_Nmprad, ">= 0");
  require(yaw_kd_Nmsprad >= 0, "yaw_kd_Nmsprad", yaw_kd_Nmsprad, ">= 0");
  require(alt_p_per_s >= 0, "alt_p_per_s", alt_p_per_s, ">= 0");
  require(pos_p_per_s >= 0, "pos_p_per_s", pos_p_per_s, ">= 0");
  require(vel_p_per_s >= 0, "vel_p_per_s", vel_p_per_s, ">= 0");
}

Eigen::Vector2d rollPitchForAcceleration(const Eigen::Vector3d& a_W, double yaw_rad, double g) {
  // Into the heading frame (world rotated by -yaw), then solve R e3 ∝ (a_x, a_y, g) with
  // R e3 = (s_pitch c_roll, -s_roll, c_pitch c_roll) at zero yaw.
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double a_x = c * a_W.x() + s * a_W.y();
  const double a_y = -s * a_W.x() + c * a_W.y();
  const double pitch = std::atan2(a_x, g);
  const double roll = std::atan2(-a_y, std::hypot(a_x, g));
  return {roll, pitch};
}

PdController::PdController(const VehicleConfig& vehicle, const PdConfig& config)
    : config_(config), mixer_(vehicle), mass_kg_(vehicle.mass_kg), dt_s_(1.0 / config.rate_hz) {
  config_.validate();
  if (!(mass_kg_ > 0)) {
    std::string msg = "pd controller: vehicle ";
    msg.append(vehicle.name).append(": mass_kg must be > 0");
    throw std::invalid_argument(msg);
  }
}

void PdController::reset() {
  have_prev_ = false;
  u1_N_ = 0;
  u234_Nm_.setZero();
  vz_ref_mps_ = 0;
  roll_ref_rad_ = 0;
  pitch_ref_rad_ = 0;
}

void PdController::update(const Setpoint& sp, const Estimate& est, std::vector<double>* sigma) {
  if (sigma->size() != static_cast<size_t>(mixer_.allocation().cols())) {
    std::string msg = "pd controller: ";
    msg.append(std::to_string(sigma->size())).append(" motor commands for ");
    msg.append(std::to_string(mixer_.allocation().cols())).append(" rotors");
    throw std::invalid_argument(msg);
  }
  if (sp.mode == Setpoint::Mode::kIdle) {
    std::fill(sigma->begin(), sigma->end(), 0.0);
    reset();
    return;
  }
  const PdConfig& c = config_;
  const Eigen::Vector3d rpy = eulerFromQuat(est.q_WB);
  const double vz = est.v_WB_W.z();
  if (!have_prev_) {
    vz_prev_mps_ = vz;
    have_prev_ = true;
  }

  // References: vertical rate from the altitude P loop (or the climb-rate stick), roll and
  // pitch from the sticks (kAttitude) or the horizontal position/velocity P loops.
  const bool rate_stick = sp.mode == Setpoint::Mode::kAttitude && sp.climb_rate_mode;
  vz_ref_mps_ = rate_stick ? sp.climb_rate_mps : c.alt_p_per_s * (sp.p_W.z() - est.p_WB.z());
  vz_ref_mps_ = std::clamp(vz_ref_mps_, -c.descent_max_mps, c.climb_max_mps);
  if (sp.mode == Setpoint::Mode::kPosition) {
    Eigen::Vector3d v_ref = Eigen::Vector3d::Zero();
    v_ref.head<2>() = c.pos_p_per_s * (sp.p_W - est.p_WB).head<2>() + sp.v_ff_W.head<2>();
    const double v_max = sp.speed_limit_mps > 0 ? sp.speed_limit_mps : c.speed_max_mps;
    if (v_ref.norm() > v_max) v_ref *= v_max / v_ref.norm();
    const Eigen::Vector3d a_W = c.vel_p_per_s * (v_ref - est.v_WB_W);
    const Eigen::Vector2d rp = rollPitchForAcceleration(a_W, rpy.z(), c.gravity_mps2);
    roll_ref_rad_ = rp.x();
    pitch_ref_rad_ = rp.y();
  } else {
    roll_ref_rad_ = sp.roll_rad;
    pitch_ref_rad_ = sp.pitch_rad;
  }
  roll_ref_rad_ = std::clamp(roll_ref_rad_, -c.angle_max_rad, c.angle_max_rad);
  pitch_ref_rad_ = std::clamp(pitch_ref_rad_, -c.angle_max_rad, c.angle_max_rad);
  yaw_ref_rad_ = sp.yaw_rad;

  // U1: PD on the vertical-rate error around hover, tilt-compensated.
  const double dvz = (vz - vz_prev_mps_) / dt_s_;
  const double tilt = std::max(std::cos(rpy.x()) * std::cos(rpy.y()), c.tilt_compensation_min);
  u1_N_ = (mass_kg_ * c.gravity_mps2 + c.vz_kp_Nspm * (vz_ref_mps_ - vz) - c.vz_kd_Ns2pm * dvz) /
          tilt;
  u1_N_ = std::max(u1_N_, 0.0);
  // U2..U4: PD on the angle errors, derivative on the measured body rate.
  const Eigen::Vector3d& w = est.w_WB_B;
  u234_Nm_ = {c.roll_kp_Nmprad * (roll_ref_rad_ - rpy.x()) - c.roll_kd_Nmsprad * w.x(),
              c.pitch_kp_Nmprad * (pitch_ref_rad_ - rpy.y()) - c.pitch_kd_Nmsprad * w.y(),
              c.yaw_kp_Nmprad * wrapPi(sp.yaw_rad - rpy.z()) - c.yaw_kd_Nmsprad * w.z()};
  mixer_.mix(u1_N_, u234_Nm_, sigma);
  vz_prev_mps_ = vz;
}

std::optional<Eigen::Quaterniond> PdController::attitudeTarget() const {
  return quatFromEuler(roll_ref_rad_, pitch_ref_rad_, yaw_ref_rad_);
}

}  // namespace quadsim
