#include "engine/control/cascaded_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/core/errors.h"
#include "engine/core/euler.h"

namespace quadsim {
namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  requireSetting(ok, "cascaded controller: ", field, value, expected);
}

int signOf(double x) { return (x > 0) - (x < 0); }

// z (unit, world) tilted back to at most tilt_max from world up, keeping its heading.
Eigen::Vector3d limitTilt(const Eigen::Vector3d& z, double tilt_max_rad, bool* limited) {
  const double tilt = std::acos(std::clamp(z.z(), -1.0, 1.0));
  *limited = tilt > tilt_max_rad;
  if (!*limited) return z;
  const Eigen::Vector2d h = z.head<2>();
  const Eigen::Vector2d dir = h.norm() > 1e-12 ? Eigen::Vector2d(h.normalized()) : Eigen::Vector2d(1, 0);
  return {std::sin(tilt_max_rad) * dir.x(), std::sin(tilt_max_rad) * dir.y(), std::cos(tilt_max_rad)};
}

}  // namespace

void CascadedConfig::validate() const {
  require(rate_hz > 0, "rate_hz", rate_hz, "> 0");
  require(tilt_max_rad > 0 && tilt_max_rad < degToRad(89), "tilt_max_rad", tilt_max_rad,
          "in (0, 89 deg)");
  require(thrust_min_fraction >= 0 && thrust_min_fraction < thrust_max_fraction,
          "thrust_min_fraction", thrust_min_fraction, "in [0, thrust_max_fraction)");
  require(thrust_max_fraction <= 1, "thrust_max_fraction", thrust_max_fraction, "<= 1");
  require(gravity_mps2 > 0, "gravity_mps2", gravity_mps2, "> 0");
  require(speed_xy_max_mps > 0, "speed_xy_max_mps", speed_xy_max_mps, "> 0");
  require(climb_max_mps > 0, "climb_max_mps", climb_max_mps, "> 0");
  require(descent_max_mps > 0, "descent_max_mps", descent_max_mps, "> 0");
  require(att_yaw_weight > 0 && att_yaw_weight <= 1, "att_yaw_weight", att_yaw_weight,
          "in (0, 1]");
  require(vel_d_cutoff_hz > 0, "vel_d_cutoff_hz", vel_d_cutoff_hz, "> 0");
  const double scalars[] = {pos_p_xy_per_s,      pos_p_z_per_s,      vel_p_xy_per_s,
                            vel_i_xy_per_s2,     vel_d_xy,           vel_p_z_per_s,
                            vel_i_z_per_s2,      vel_d_z,            vel_i_limit_xy_mps2,
                            vel_i_limit_z_mps2,  att_p_rp_per_s,     att_p_yaw_per_s,
                            rate_max_rp_radps,   rate_max_yaw_radps};
  for (double g : scalars) require(g >= 0, "gain or limit", g, ">= 0");
  for (int i = 0; i < 3; ++i) {
    require(rate_p_per_s[i] >= 0, "rate_p_per_s", rate_p_per_s[i], ">= 0");
    require(rate_i_per_s2[i] >= 0, "rate_i_per_s2", rate_i_per_s2[i], ">= 0");
    require(rate_d[i] >= 0, "rate_d", rate_d[i], ">= 0");
    require(rate_i_limit_radps2[i] >= 0, "rate_i_limit_radps2", rate_i_limit_radps2[i], ">= 0");
  }
}

Eigen::Quaterniond attitudeFromBodyZ(const Eigen::Vector3d& z_B_W, double yaw_rad) {
  // PX4 ControlMath::bodyzToAttitude: x_B is the heading direction's horizontal axis
  // y_C = (-sin yaw, cos yaw, 0) crossed with z_B, which for R = Rz Ry Rx reproduces the
  // Z-Y-X yaw exactly (x_B = (c_yaw c_pitch, s_yaw c_pitch, -s_pitch) is orthogonal to y_C).
  const Eigen::Vector3d z = z_B_W.normalized();
  const Eigen::Vector3d y_C(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  const Eigen::Vector3d x = y_C.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  return Eigen::Quaterniond(R).normalized();
}

CascadedController::CascadedController(const VehicleConfig& vehicle,
                                       const CascadedConfig& config)
    : config_(config),
      mixer_(vehicle),
      mass_kg_(vehicle.mass_kg),
      I_B_(vehicle.inertia_kgm2),
      drag_linear_Nspm_(vehicle.drag_linear_Nspm),
      drag_quadratic_Nspm2_(vehicle.drag_quadratic_Nspm2),
      dt_s_(1.0 / config.rate_hz) {
  config_.validate();
  if (!(mass_kg_ > 0)) {
    std::string msg = "cascaded controller: vehicle ";
    msg.append(vehicle.name).append(": mass_kg must be > 0");
    throw std::invalid_argument(msg);
  }
  thrust_min_N_ = config_.thrust_min_fraction * mixer_.maxCollectiveThrust_N();
  thrust_max_N_ = config_.thrust_max_fraction * mixer_.maxCollectiveThrust_N();
  tan_tilt_max_ = std::tan(config_.tilt_max_rad);
}

void CascadedController::reset() {
  vel_i_mps2_.setZero();
  rate_i_radps2_.setZero();
  dv_filt_W_.setZero();
  have_prev_ = false;
  sat_xy_ = false;
  sat_z_ = 0;
  sat_tau_.setZero();
  sat_thrust_ = 0;
  w_sp_B_.setZero();
  thrust_sp_N_ = 0;
}

void CascadedController::update(const Setpoint& sp, const Estimate& est,
                                std::vector<double>* sigma) {
  if (sigma->size() != static_cast<size_t>(mixer_.allocation().cols())) {
    std::string msg = "cascaded controller: ";
    msg.append(std::to_string(sigma->size())).append(" motor commands for ");
    msg.append(std::to_string(mixer_.allocation().cols())).append(" rotors");
    throw std::invalid_argument(msg);
  }
  if (sp.mode == Setpoint::Mode::kIdle) {
    std::fill(sigma->begin(), sigma->end(), 0.0);
    reset();
    q_sp_WB_ = est.q_WB;
    return;
  }
  if (!have_prev_) {
    v_prev_W_ = est.v_WB_W;
    w_prev_B_ = est.w_WB_B;
    have_prev_ = true;
  }
  const Eigen::Vector3d z_B_W = est.q_WB * Eigen::Vector3d::UnitZ();
  double thrust_N = 0;

  if (sp.mode == Setpoint::Mode::kPosition) {
    // Position P + feed-forward -> velocity set point within the speed limits.
    const Eigen::Vector3d e_p = sp.p_W - est.p_WB;
    Eigen::Vector3d v_sp;
    v_sp.head<2>() = config_.pos_p_xy_per_s * e_p.head<2>() + sp.v_ff_W.head<2>();
    const double v_xy_max = sp.speed_limit_mps > 0 ? sp.speed_limit_mps : config_.speed_xy_max_mps;
    const bool xy_limited = v_sp.head<2>().norm() > v_xy_max;
    if (xy_limited) v_sp.head<2>() *= v_xy_max / v_sp.head<2>().norm();
    const double vz_raw = config_.pos_p_z_per_s * e_p.z() + sp.v_ff_W.z();
    v_sp.z() = std::clamp(vz_raw, -config_.descent_max_mps, config_.climb_max_mps);
    // d(v_sp)/dt of the unlimited P law for a fixed target: Kp (v_ff - v).
    Eigen::Vector3d a_ff = Eigen::Vector3d::Zero();
    if (config_.accel_feedforward) {
      if (!xy_limited)
        a_ff.head<2>() = config_.pos_p_xy_per_s * (sp.v_ff_W - est.v_WB_W).head<2>();
      if (v_sp.z() == vz_raw) a_ff.z() = config_.pos_p_z_per_s * (sp.v_ff_W.z() - est.v_WB_W.z());
    }
    // Thrust vector -> attitude (body z along it, yaw from the set point); the collective
    // is its projection on the current body z (what the rotors can deliver along it now).
    const Eigen::Vector3d T_W = thrustVector_W(v_sp, a_ff, est, true);
    q_sp_WB_ = attitudeFromBodyZ(T_W.normalized(), sp.yaw_rad);
    thrust_N = T_W.dot(z_B_W);
  } else {
    // kAttitude: the pilot's angles (tilt-limited), altitude or climb rate on thrust.
    vel_i_mps2_.head<2>().setZero();
    const Eigen::Quaterniond q_in = quatFromEuler(sp.roll_rad, sp.pitch_rad, sp.yaw_rad);
    bool limited = false;
    const Eigen::Vector3d z_sp =
        limitTilt(q_in * Eigen::Vector3d::UnitZ(), config_.tilt_max_rad, &limited);
    q_sp_WB_ = limited ? attitudeFromBodyZ(z_sp, sp.yaw_rad) : q_in;
    Eigen::Vector3d v_sp = Eigen::Vector3d::Zero();
    const double vz_raw = sp.climb_rate_mode ? sp.climb_rate_mps
                                             : config_.pos_p_z_per_s * (sp.p_W.z() - est.p_WB.z());
    v_sp.z() = std::clamp(vz_raw, -config_.descent_max_mps, config_.climb_max_mps);
    Eigen::Vector3d a_ff = Eigen::Vector3d::Zero();
    if (config_.accel_feedforward && !sp.climb_rate_mode && v_sp.z() == vz_raw)
      a_ff.z() = -config_.pos_p_z_per_s * est.v_WB_W.z();
    const Eigen::Vector3d T_W = thrustVector_W(v_sp, a_ff, est, false);
    // Vertical component T_z needs T_z / cos(tilt) along the current body z.
    thrust_N = T_W.z() / std::max(z_B_W.z(), std::cos(config_.tilt_max_rad));
  }
  thrust_sp_N_ = std::clamp(thrust_N, thrust_min_N_, thrust_max_N_);
  w_sp_B_ = rateSetpoint(q_sp_WB_, est);
  mixOut(thrust_sp_N_, w_sp_B_, est, sigma);
  v_prev_W_ = est.v_WB_W;
  w_prev_B_ = est.w_WB_B;
}

Eigen::Vector3d CascadedController::thrustVector_W(const Eigen::Vector3d& v_sp_W,
                                                   const Eigen::Vector3d& a_ff_W,
                                                   const Estimate& est, bool horizontal) {
  const CascadedConfig& c = config_;
  const Eigen::Vector3d e_v = v_sp_W - est.v_WB_W;
  // Derivative on the measured velocity, first-order low pass.
  const Eigen::Vector3d dv_raw = (est.v_WB_W - v_prev_W_) / dt_s_;
  const double alpha = dt_s_ / (dt_s_ + 1.0 / (2 * kPi * c.vel_d_cutoff_hz));
  dv_filt_W_ += alpha * (dv_raw - dv_filt_W_);

  // Drag at the velocity set point as acceleration, with the body drag coefficients taken
  // on the world axes (exact when level with equal x and y drag, as every shipped airframe;
  // rotating by the current attitude instead couples a large horizontal set point into z).
  Eigen::Vector3d a_drag_W = Eigen::Vector3d::Zero();
  if (c.drag_feedforward) {
    Eigen::Vector3d v = v_sp_W;
    if (!horizontal) v.head<2>().setZero();
    a_drag_W = (drag_linear_Nspm_.cwiseProduct(v) +
                v.norm() * drag_quadratic_Nspm2_.cwiseProduct(v)) / mass_kg_;
  }

  // Vertical first: gravity + PID, within the collective thrust limits.
  const double a_z = c.vel_p_z_per_s * e_v.z() + vel_i_mps2_.z() - c.vel_d_z * dv_filt_W_.z() +
                     a_drag_W.z() + a_ff_W.z();
  const double T_z_raw = mass_kg_ * (a_z + c.gravity_mps2);
  const double T_z = std::clamp(T_z_raw, thrust_min_N_, thrust_max_N_);
  sat_z_ = T_z_raw > thrust_max_N_ ? 1 : (T_z_raw < thrust_min_N_ ? -1 : 0);
  // Anti-windup (conditional integration): freeze when the thrust limit or the mixer
  // already stops the axis in the direction the error pushes.
  const int push_z = signOf(e_v.z());
  if (push_z == 0 || (push_z != sat_z_ && push_z != sat_thrust_)) {
    vel_i_mps2_.z() += c.vel_i_z_per_s2 * e_v.z() * dt_s_;
  }
  vel_i_mps2_.z() = std::clamp(vel_i_mps2_.z(), -c.vel_i_limit_z_mps2, c.vel_i_limit_z_mps2);
  if (!horizontal) return {0, 0, T_z};

  // Horizontal with what the tilt limit and the thrust budget leave (vertical priority,
  // as PX4's PositionControl).
  const Eigen::Vector2d a_xy = c.vel_p_xy_per_s * e_v.head<2>() + vel_i_mps2_.head<2>() -
                               c.vel_d_xy * dv_filt_W_.head<2>() + a_drag_W.head<2>() +
                               a_ff_W.head<2>();
  Eigen::Vector2d T_xy = mass_kg_ * a_xy;
  const double T_xy_max = std::min(T_z * tan_tilt_max_,
                                   std::sqrt(std::max(0.0, thrust_max_N_ * thrust_max_N_ - T_z * T_z)));
  sat_xy_ = T_xy.norm() > T_xy_max;
  if (sat_xy_) T_xy *= T_xy_max / T_xy.norm();
  // Freeze the horizontal integrator while limited, unless the error would unwind it.
  // (PX4's tracking anti-windup, back-calculation with gain 2/Kp, was tried: it left the
  // Crazyflie 0.11 m short of a 5 m step after 10 s.)
  if (!sat_xy_ || e_v.head<2>().dot(T_xy) < 0) {
    vel_i_mps2_.head<2>() += c.vel_i_xy_per_s2 * e_v.head<2>() * dt_s_;
  }
  const double n = vel_i_mps2_.head<2>().norm();
  if (n > c.vel_i_limit_xy_mps2) vel_i_mps2_.head<2>() *= c.vel_i_limit_xy_mps2 / n;
  return {T_xy.x(), T_xy.y(), T_z};
}

Eigen::Vector3d CascadedController::rateSetpoint(const Eigen::Quaterniond& q_sp_WB,
                                                 const Estimate& est) const {
  // Brescianini, Hehn, D'Andrea, "Nonlinear quadrocopter attitude control", ETH Zurich
  // tech. report 2013, as in PX4 AttitudeControl::update: first the shortest rotation that
  // brings the current thrust axis onto the desired one (reduced attitude), then only
  // att_yaw_weight of the remaining yaw rotation; P on the resulting quaternion error.
  const Eigen::Quaterniond q = est.q_WB.normalized();
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = q_sp_WB * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond q_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d) * q;
  if (e_z.dot(e_z_d) < -1.0 + 1e-9) q_red = q_sp_WB;  // upside down: no unique shortest turn
  Eigen::Quaterniond q_mix = q_red.inverse() * q_sp_WB;  // a rotation about body z
  if (q_mix.w() < 0) q_mix.coeffs() *= -1;
  const double w = config_.att_yaw_weight;
  const double half = std::atan2(q_mix.z(), q_mix.w());
  const Eigen::Quaterniond q_d =
      q_red * Eigen::Quaterniond(std::cos(w * half), 0, 0, std::sin(w * half));
  Eigen::Quaterniond q_e = q.inverse() * q_d;
  if (q_e.w() < 0) q_e.coeffs() *= -1;
  const Eigen::Vector3d e = 2.0 * q_e.vec();  // ~ rotation vector, body axes
  // The yaw part carries only w of the yaw error, so its gain is divided by w (PX4).
  const Eigen::Vector3d k(config_.att_p_rp_per_s, config_.att_p_rp_per_s,
                          config_.att_p_yaw_per_s / w);
  Eigen::Vector3d w_sp = k.cwiseProduct(e);
  w_sp.x() = std::clamp(w_sp.x(), -config_.rate_max_rp_radps, config_.rate_max_rp_radps);
  w_sp.y() = std::clamp(w_sp.y(), -config_.rate_max_rp_radps, config_.rate_max_rp_radps);
  w_sp.z() = std::clamp(w_sp.z(), -config_.rate_max_yaw_radps, config_.rate_max_yaw_radps);
  return w_sp;
}

void CascadedController::mixOut(double thrust_N, const Eigen::Vector3d& w_sp_B,
                                const Estimate& est, std::vector<double>* sigma) {
  const CascadedConfig& c = config_;
  const Eigen::Vector3d& w = est.w_WB_B;
  const Eigen::Vector3d e_w = w_sp_B - w;
  const Eigen::Vector3d dw = (w - w_prev_B_) / dt_s_;
  const Eigen::Vector3d alpha = c.rate_p_per_s.cwiseProduct(e_w) + rate_i_radps2_ -
                                c.rate_d.cwiseProduct(dw);
  // Euler's equation: tau = I dw/dt + w x I w.
  const Eigen::Vector3d tau_B = I_B_ * alpha + w.cross(I_B_ * w);

  const RotorVector f = mixer_.allocate(thrust_N, tau_B);
  const Eigen::Vector4d got = mixer_.allocation() * f;
  // What the mixer could not deliver, with its sign, for the integrators' anti-windup.
  for (int i = 0; i < 3; ++i) {
    const double miss = tau_B[i] - got[i + 1];
    sat_tau_[i] = std::abs(miss) > 1e-6 * std::abs(tau_B[i]) + 1e-12 ? signOf(miss) : 0;
  }
  const double miss_T = thrust_N - got[0];
  sat_thrust_ = std::abs(miss_T) > 1e-6 * thrust_N + 1e-12 ? signOf(miss_T) : 0;

  for (int i = 0; i < 3; ++i) {
    const int push = signOf(e_w[i]);
    if (push == 0 || push != sat_tau_[i]) rate_i_radps2_[i] += c.rate_i_per_s2[i] * e_w[i] * dt_s_;
    rate_i_radps2_[i] =
        std::clamp(rate_i_radps2_[i], -c.rate_i_limit_radps2[i], c.rate_i_limit_radps2[i]);
  }
  for (size_t i = 0; i < sigma->size(); ++i)
    (*sigma)[i] = mixer_.throttleForThrust(i, f[static_cast<Eigen::Index>(i)]);
}

bool CascadedController::motorFailed(size_t channel) {
  if (motor_available_.empty()) motor_available_.assign(static_cast<size_t>(mixer_.allocation().cols()), true);
  if (channel >= motor_available_.size() || !motor_available_[channel]) return false;
  std::vector<bool> next = motor_available_;
  next[channel] = false;
  if (!mixer_.setAvailable(next)) return false;
  motor_available_ = next;
  return true;
}

}  // namespace quadsim
