// The decentralized PD controller of the published Diponegoro xPC real-time quadrotor
// simulator (the dipo_quad vehicle file cites it): independent PD loops on vertical rate,
// roll, pitch and yaw produce U1 = sum of thrusts [N] and U2..U4 = body torques [N m],
// which the Mixer turns into throttles (DESIGN.md §4 Controllers, `pd`).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "engine/control/controller.h"
#include "engine/control/mixer.h"
#include "engine/physics/vehicle_config.h"

namespace quadsim {

/// Gains and limits. The PD gains are the published Ziegler-Nichols values of document 002
/// for the 1.8 kg dipo_quad, in its physical units (U1 in N, U2..U4 in N m); on another
/// airframe they are simply these numbers, not rescaled.
struct PdConfig {
  double rate_hz = 100;  // sample time 0.01 s (both Diponegoro rigs)

  // U1 = (m g + Kp e_vz + Kd de_vz/dt) / (cos roll cos pitch), e_vz = vz_ref - vz; the
  // derivative acts on the measured vertical rate (de/dt ~ -dvz/dt), so a step of vz_ref
  // gives no kick. Closed loop: (m + Kd) dvz/dt = Kp (vz_ref - vz), i.e. a first-order lag of
  // time constant (m + Kd) / Kp = 0.3625 s for dipo_quad.
  double vz_kp_Nspm = 6.0;     // [N per m/s]
  double vz_kd_Ns2pm = 0.375;  // [N per m/s^2]
  // The cos roll cos pitch divisor is floored here so a large tilt cannot ask for
  // unbounded thrust.
  double tilt_compensation_min = 0.5;

  // U2..U4 = Kp (angle_ref - angle) - Kd (measured body rate p, q, r). Body rates stand in
  // for Euler-angle rates (equal at small angles); the yaw error is wrapped to (-pi, pi].
  double roll_kp_Nmprad = 12.0;
  double roll_kd_Nmsprad = 2.177;
  double pitch_kp_Nmprad = 12.0;
  double pitch_kd_Nmsprad = 2.177;
  double yaw_kp_Nmprad = 1.8;
  double yaw_kd_Nmsprad = 0.844;

  // Outer altitude loop (kPosition, and kAttitude without climb_rate_mode):
  // vz_ref = alt_p (z_ref - z). With the inner lag tau = 0.3625 s the altitude loop is
  // tau s^2 + s + alt_p = 0; alt_p = 1 / (4 tau) = 0.69 makes it critically damped, so 0.65
  // (zeta = 1.03, no overshoot). Not published: our choice.
  double alt_p_per_s = 0.65;
  double climb_max_mps = 2.0;
  double descent_max_mps = 1.0;

  // Outer horizontal loop of kPosition (not in document 002, which flew on pilot sticks):
  // P on position -> velocity reference (capped at speed_max_mps), P on velocity ->
  // acceleration -> roll/pitch references; closed loop s^2 + vel_p s + vel_p pos_p = 0,
  // omega_n 0.85 rad/s, zeta 0.94, well below the attitude loop (dominant pole 6.2 rad/s).
  double pos_p_per_s = 0.45;
  double vel_p_per_s = 1.6;
  double speed_max_mps = 3.0;
  // Roll/pitch references are clamped to this (the rigs' +-20 deg stick range).
  double angle_max_rad = 20.0 * 3.14159265358979323846 / 180.0;

  double gravity_mps2 = 9.80665;

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// Decentralized PD flight controller; see PdConfig for the laws.
class PdController : public Controller {
 public:
  /// Throws std::invalid_argument for a bad config or an airframe the Mixer rejects.
  PdController(const VehicleConfig& vehicle, const PdConfig& config);

  double rate_hz() const override { return config_.rate_hz; }
  void update(const Setpoint& setpoint, const Estimate& estimate,
              std::vector<double>* sigma) override;
  void reset() override;
  /// The roll and pitch references of the last update (yaw: the set point's).
  std::optional<Eigen::Quaterniond> attitudeTarget() const override;
  double thrustTarget_N() const override { return u1_N_; }

  const PdConfig& config() const { return config_; }
  /// The last U1 [N] and (U2, U3, U4) [N m] handed to the Mixer.
  double u1_N() const { return u1_N_; }
  const Eigen::Vector3d& u234_Nm() const { return u234_Nm_; }
  /// The last vertical-rate, roll and pitch references.
  double vzReference_mps() const { return vz_ref_mps_; }
  double rollReference_rad() const { return roll_ref_rad_; }
  double pitchReference_rad() const { return pitch_ref_rad_; }

 private:
  PdConfig config_;
  Mixer mixer_;
  double mass_kg_;
  double dt_s_;

  // Per-update state.
  double vz_prev_mps_ = 0;
  bool have_prev_ = false;
  double u1_N_ = 0;
  Eigen::Vector3d u234_Nm_ = Eigen::Vector3d::Zero();
  double vz_ref_mps_ = 0;
  double roll_ref_rad_ = 0;
  double pitch_ref_rad_ = 0;
  double yaw_ref_rad_ = 0;
};

/// Roll and pitch [rad] (Z-Y-X, FLU) whose thrust direction gives the horizontal world
/// acceleration a_W [m/s^2] (z ignored) at heading yaw_rad against gravity g: the thrust
/// axis R e3 = (c_yaw s_pitch c_roll + s_yaw s_roll, s_yaw s_pitch c_roll - c_yaw s_roll,
/// c_pitch c_roll), so in the heading frame +x needs POSITIVE pitch (nose down) and +y
/// needs NEGATIVE roll.
Eigen::Vector2d rollPitchForAcceleration(const Eigen::Vector3d& a_W, double yaw_rad, double g);

}  // namespace quadsim
