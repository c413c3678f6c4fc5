// The default built-in flight controller (DESIGN.md §4 Controllers): a PX4-style cascade
// position P -> velocity PID -> thrust vector and attitude set point -> attitude P on the
// quaternion error -> body-rate PID -> torque -> Mixer.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "engine/control/controller.h"
#include "engine/control/mixer.h"
#include "engine/physics/vehicle_config.h"

namespace quadsim {

/// Gains and limits of the cascade. Every gain is vehicle-independent: the position and
/// velocity loops produce accelerations [m/s^2] that are multiplied by the vehicle's mass,
/// the attitude and rate loops produce angular accelerations [rad/s^2] that are multiplied
/// by its inertia, so one set of defaults flies a 27 g Crazyflie and a 2.5 kg hexarotor.
/// Defaults follow PX4's multicopter defaults where PX4's gain is already in these units
/// (MPC_XY_P, MPC_Z_P, MPC_*_VEL_*_ACC, MC_*_P, MC_*RATE_MAX); the rate-loop gains, which
/// PX4 expresses in normalised torque, are chosen here as loop bandwidths (see below).
struct CascadedConfig {
  double rate_hz = 500;  // DESIGN.md §2 default controller rate

  // Position P: velocity set point per metre of error [1/s] (PX4 MPC_XY_P 0.95, MPC_Z_P 1).
  double pos_p_xy_per_s = 0.95;
  double pos_p_z_per_s = 1.0;

  // Velocity PID, output acceleration [m/s^2]. Vertical: PX4 MPC_Z_VEL_{P,I,D}_ACC 4, 2, 0.
  // Horizontal: PX4 has P 1.8, I 0.4, D 0.2 behind a jerk-limited trajectory generator. Fed
  // raw 5 m position steps (as here) those wound the integrator up while the tilt limit
  // held the vehicle back: iris overshot by 0.17 m and settled to 0.1 m in 8.5 s. P 3 and
  // I 0.2 measured 0.03 m overshoot and 4.2 s. D acts on the measured velocity (no
  // set-point kick), low-passed at vel_d_cutoff_hz.
  double vel_p_xy_per_s = 3.0;
  double vel_i_xy_per_s2 = 0.2;
  double vel_d_xy = 0.2;
  double vel_p_z_per_s = 4.0;
  double vel_i_z_per_s2 = 2.0;
  double vel_d_z = 0.0;
  double vel_d_cutoff_hz = 10.0;
  // Anti-windup: each integrator is clamped to this acceleration and frozen while its axis
  // saturates (tilt limit, thrust limits or the mixer).
  double vel_i_limit_xy_mps2 = 2.0;
  double vel_i_limit_z_mps2 = 4.0;

  // Speed limits of the velocity set point [m/s] (Setpoint::speed_limit_mps > 0 overrides
  // the horizontal one). PX4 MPC_Z_VEL_MAX_UP 3, MPC_Z_VEL_MAX_DN 1.5.
  double speed_xy_max_mps = 5.0;
  double climb_max_mps = 3.0;
  double descent_max_mps = 1.5;

  // Thrust vector limits: the body z axis stays within tilt_max_rad of world up, and the
  // collective thrust within [min, max] x Mixer::maxCollectiveThrust_N().
  double tilt_max_rad = 35.0 * 3.14159265358979323846 / 180.0;
  double thrust_min_fraction = 0.05;
  double thrust_max_fraction = 0.9;
  double gravity_mps2 = 9.80665;  // the hover feed-forward m g; integrators absorb the rest
  // Adds the vehicle file's body drag at the velocity set point, f = D v_sp (+ the
  // quadratic term), to the thrust vector. Without it a strongly damped airframe (the
  // Crazyflie's rotor drag is 2 N s/m per kg) flies at half its velocity set point and the
  // integrators, slow by design, overshoot when they catch up.
  bool drag_feedforward = true;
  // Adds the derivative of the position loop's velocity set point, d(v_sp)/dt =
  // Kp (v_ff - v) while the set point is not speed-limited, as an acceleration feed-forward
  // (PX4 gets one from its trajectory generator). The error then obeys
  // (s + Kp)(s^2 + Kv s + Ki) = 0: a real position pole at -Kp (no overshoot) and nothing
  // left for the integrator to wind up on once the vehicle tracks (without it the 10 m
  // take-off crept in on the slow integrator pole: 2.5 cm short after 10 s, 0.8 mm with it).
  bool accel_feedforward = true;

  // Attitude P on the quaternion error: body-rate set point per radian [1/s] (PX4 MC_ROLL_P,
  // MC_PITCH_P 6.5, MC_YAW_P 2.8), and the rate set-point limits (MC_*RATE_MAX 220, 200 deg/s).
  double att_p_rp_per_s = 6.5;
  double att_p_yaw_per_s = 2.8;
  // Share of the yaw error corrected together with roll/pitch (PX4 MC_YAW_WEIGHT): the
  // reduced attitude (thrust direction) is always corrected first, yaw after.
  double att_yaw_weight = 0.4;
  double rate_max_rp_radps = 220.0 * 3.14159265358979323846 / 180.0;
  double rate_max_yaw_radps = 200.0 * 3.14159265358979323846 / 180.0;

  // Body-rate PID per axis (roll, pitch, yaw), output angular acceleration [rad/s^2]. The P
  // gain is the rate loop's bandwidth [rad/s]: 20 rad/s keeps ~60 deg of phase margin with
  // the slowest shipped motor (tau 30 ms); yaw, whose torque comes only from the propeller
  // drag, gets 8. The integrator's zero sits at Ki/Kp = 2 rad/s (roll, pitch), 1 (yaw),
  // a decade below crossover. D acts on the measured rate.
  Eigen::Vector3d rate_p_per_s = Eigen::Vector3d(20.0, 20.0, 8.0);
  Eigen::Vector3d rate_i_per_s2 = Eigen::Vector3d(40.0, 40.0, 8.0);
  Eigen::Vector3d rate_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_i_limit_radps2 = Eigen::Vector3d(20.0, 20.0, 5.0);

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// PX4-style cascaded multirotor controller for any airframe the Mixer accepts.
class CascadedController : public Controller {
 public:
  /// Throws std::invalid_argument for a bad config or an airframe the Mixer rejects.
  CascadedController(const VehicleConfig& vehicle, const CascadedConfig& config);

  double rate_hz() const override { return config_.rate_hz; }
  void update(const Setpoint& setpoint, const Estimate& estimate,
              std::vector<double>* sigma) override;
  void reset() override;
  std::optional<Eigen::Quaterniond> attitudeTarget() const override { return q_sp_WB_; }
  double thrustTarget_N() const override { return thrust_sp_N_; }
  double yawRateTarget_radps() const override { return w_sp_B_.z(); }
  /// Takes the motor out of the mixer (if the rest can still control the vehicle).
  bool motorFailed(size_t channel) override;

  const CascadedConfig& config() const { return config_; }
  const Mixer& mixer() const { return mixer_; }

  /// Set points of the last update(), for logs and tests.
  const Eigen::Quaterniond& attitudeSetpoint() const { return q_sp_WB_; }
  const Eigen::Vector3d& rateSetpoint_B() const { return w_sp_B_; }
  double thrustSetpoint_N() const { return thrust_sp_N_; }

 private:
  // Velocity PID + gravity -> limited thrust vector [N], world ENU; updates the velocity
  // integrators. With horizontal false only the vertical axis runs (x, y of the result 0).
  Eigen::Vector3d thrustVector_W(const Eigen::Vector3d& v_sp_W, const Eigen::Vector3d& a_ff_W,
                                 const Estimate& est, bool horizontal);
  // Attitude P (reduced attitude first, then yaw) -> body-rate set point [rad/s].
  Eigen::Vector3d rateSetpoint(const Eigen::Quaterniond& q_sp_WB, const Estimate& est) const;
  // Rate PID -> torque [N m], body FLU, then the Mixer; updates the rate integrators.
  void mixOut(double thrust_N, const Eigen::Vector3d& w_sp_B, const Estimate& est,
              std::vector<double>* sigma);

  CascadedConfig config_;
  Mixer mixer_;
  std::vector<bool> motor_available_;
  double mass_kg_;
  Eigen::Matrix3d I_B_;
  Eigen::Vector3d drag_linear_Nspm_;
  Eigen::Vector3d drag_quadratic_Nspm2_;
  double dt_s_;
  double thrust_min_N_;
  double thrust_max_N_;
  double tan_tilt_max_ = 0;  // tan(config_.tilt_max_rad), once

  // Per-update state.
  Eigen::Vector3d vel_i_mps2_ = Eigen::Vector3d::Zero();      // velocity integrator, world
  Eigen::Vector3d rate_i_radps2_ = Eigen::Vector3d::Zero();   // rate integrator, body
  Eigen::Vector3d v_prev_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_filt_W_ = Eigen::Vector3d::Zero();       // filtered dv/dt
  Eigen::Vector3d w_prev_B_ = Eigen::Vector3d::Zero();
  bool have_prev_ = false;
  bool sat_xy_ = false;          // horizontal thrust limited (tilt or thrust budget)
  int sat_z_ = 0;                // +1 vertical thrust at max, -1 at min, 0 free
  Eigen::Vector3i sat_tau_ = Eigen::Vector3i::Zero();  // mixer could not deliver, sign
  int sat_thrust_ = 0;           // mixer shifted the collective: +1 less, -1 more
  Eigen::Quaterniond q_sp_WB_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_sp_B_ = Eigen::Vector3d::Zero();
  double thrust_sp_N_ = 0;
};

/// The attitude whose body z axis is z_B_W (unit, world) and whose Z-Y-X yaw is yaw_rad
/// (PX4's bodyzToAttitude); z_B_W must not be horizontal.
Eigen::Quaterniond attitudeFromBodyZ(const Eigen::Vector3d& z_B_W, double yaw_rad);

}  // namespace quadsim
