// Cross-check of the engine against an independent RK4 integration of the Newton-Euler
// equations (DESIGN.md §4, §8). The reference model below is written from the physics, not
// from engine code: no Rotor, no World, no Bullet. It reads only the numbers in a
// VehicleConfig.
//
// Reference model, continuous time, state x = [p_W, v_W, q_WB, w_B, W_1..W_N]:
//   motor      dW_i/dt = (W_cmd,i - W_i) / tau,  tau = tau_up if W_cmd,i > W_i else tau_down,
//              W_cmd,i = clamp(cr sigma_i + W_b, W_min, W_max);
//   rotor i    force  T_i a_i with T_i = kf_i W_i^2, at r_i: moment r_i x T_i a_i;
//              reactive torque -s_i km_i W_i^2 a_i (s = +1 ccw, -1 cw);
//              gyroscopic -J_i (w_B x s_i W_i a_i), acceleration reaction -J_i s_i dW_i/dt a_i;
//   drag       f_B = -D v_B - C |v_B| v_B (per body axis), v_B = R_WB^T v_W;
//   body       m dv_W/dt = R_WB f_B + m g,  I dw_B/dt = tau_B - w_B x (I w_B),
//              dq_WB/dt = 1/2 q_WB (0, w_B).
// The commands are piecewise constant over physics ticks, exactly as the engine sees them.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/body_state.h"
#include "engine/core/euler.h"
#include "engine/physics/vehicle.h"
#include "engine/physics/vehicle_config.h"
#include "engine/physics/world.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kRateHz = 1000;  // the engine's default physics rate
constexpr double kGravity_mps2 = 9.80665;
constexpr double kFlight_s = 3.0;
constexpr double kCompareEvery_s = 0.1;
constexpr double kSegment_s = 0.5;  // a new open-loop command every 0.5 s

// Tolerances of the engine against the reference over the whole flight.
constexpr double kPositionTol_m = 0.02;
constexpr double kAttitudeTol_deg = 0.5;

// RK4 sub-steps per physics tick. 4 gives h = 0.25 ms. The right-hand side is smooth inside
// each tick (the commands, and so tau_up/tau_down, change only at tick boundaries, and a
// first-order lag approaches its target without crossing it). The fastest time constant is
// the motor's, tau >= 12 ms, so h / tau <= 0.02 and RK4's local error ~ (h/tau)^5 / 120 is
// far below anything the comparison can see. Rk4Reference.StepIsConverged checks this
// against h = 0.05 ms.
constexpr int kRk4Substeps = 4;

// ---------------------------------------------------------------------------------------
// Independent reference model.

/// What the reference may deliberately get wrong, to show the comparison can fail.
struct ReferenceOptions {
  int flip_spin_channel = -1;     // this rotor's spin reversed in the reference only
  bool rotor_gyroscopic = true;   // -J (w x s W a) included
  bool diagonal_inertia = false;  // products of inertia dropped
};

/// One rotor as the reference model sees it: plain numbers.
struct RefRotor {
  Vector3d r_B;  // hub from the CoM, body
  Vector3d a_B;  // unit thrust axis, body
  double s = 1;  // +1 ccw, -1 cw
  double kf = 0, km = 0;
  double J_gyro = 0;   // J_r in the gyroscopic term (0 when that term is dropped)
  double J_accel = 0;  // J_r in the acceleration reaction
  double tau_up = 0, tau_down = 0;
  double w_min = 0, w_max = 0, cr = 0, w_b = 0;
};

/// Flat state layout: p_W [0,3), v_W [3,6), q_WB (w, x, y, z) [6,10), w_B [10,13),
/// rotor speeds [13, 13 + N).
constexpr int kP = 0, kV = 3, kQ = 6, kW = 10, kRotors = 13;

class ReferenceModel {
 public:
  ReferenceModel(const VehicleConfig& c, const ReferenceOptions& options)
      : mass_(c.mass_kg),
        I_(options.diagonal_inertia ? Matrix3d(c.inertia_kgm2.diagonal().asDiagonal())
                                    : c.inertia_kgm2),
        I_inv_(I_.inverse()),
        D_(c.drag_linear_Nspm),
        C_(c.drag_quadratic_Nspm2) {
    for (size_t i = 0; i < c.rotors.size(); ++i) {
      const RotorConfig& rc = c.rotors[i];
      const MotorConfig& m = rc.motor;
      RefRotor r;
      r.r_B = rc.p_BR_B;
      r.a_B = rc.axis_B.normalized();
      r.s = rc.spin == Spin::kCcw ? 1.0 : -1.0;
      if (static_cast<int>(i) == options.flip_spin_channel) r.s = -r.s;
      r.kf = m.kf_Ns2;
      r.km = m.km_Nms2;
      r.J_gyro = options.rotor_gyroscopic ? m.rotor_inertia_kgm2 : 0.0;
      r.J_accel = m.rotor_inertia_kgm2;
      r.tau_up = m.tau_up_s;
      r.tau_down = m.tau_down_s;
      r.w_min = m.omega_min_radps;
      r.w_max = m.omega_max_radps;
      r.cr = m.cr_radps;
      r.w_b = m.omega_b_radps;
      rotors_.push_back(r);
    }
  }

  int size() const { return kRotors + static_cast<int>(rotors_.size()); }

  VectorXd pack(const BodyState& s, const std::vector<double>& omega) const {
    VectorXd x(size());
    x.segment<3>(kP) = s.p_WB;
    x.segment<3>(kV) = s.v_WB_W;
    const Quaterniond q = s.q_WB.normalized();
    x.segment<4>(kQ) << q.w(), q.x(), q.y(), q.z();
    x.segment<3>(kW) = s.w_WB_B;
    for (size_t i = 0; i < rotors_.size(); ++i) x(kRotors + static_cast<int>(i)) = omega[i];
    return x;
  }

  static Quaterniond attitude(const VectorXd& x) {
    return Quaterniond(x(kQ), x(kQ + 1), x(kQ + 2), x(kQ + 3)).normalized();
  }

  /// dx/dt for throttle commands sigma.
  VectorXd derivative(const VectorXd& x, const std::vector<double>& sigma) const {
    const Vector3d v_W = x.segment<3>(kV);
    const Quaterniond q_raw(x(kQ), x(kQ + 1), x(kQ + 2), x(kQ + 3));
    const Matrix3d R_WB = q_raw.normalized().toRotationMatrix();
    const Vector3d w_B = x.segment<3>(kW);

    VectorXd dx(size());
    Vector3d f_B = Vector3d::Zero();
    Vector3d tau_B = Vector3d::Zero();
    for (size_t i = 0; i < rotors_.size(); ++i) {
      const RefRotor& r = rotors_[i];
      const int k = kRotors + static_cast<int>(i);
      const double W = x(k);
      const double W_cmd =
          std::clamp(r.cr * std::clamp(sigma[i], 0.0, 1.0) + r.w_b, r.w_min, r.w_max);
      const double tau = W_cmd > W ? r.tau_up : r.tau_down;
      const double W_dot = (W_cmd - W) / tau;
      dx(k) = W_dot;

      const Vector3d thrust_B = r.kf * W * W * r.a_B;
      f_B += thrust_B;
      tau_B += r.r_B.cross(thrust_B);
      tau_B -= r.s * r.km * W * W * r.a_B;
      // Rotor angular momentum h = J s W a, fixed in the body: the body feels -(w x h), -dh/dt.
      tau_B -= r.J_gyro * w_B.cross(r.s * W * r.a_B);
      tau_B -= r.J_accel * r.s * W_dot * r.a_B;
    }
    const Vector3d v_B = R_WB.transpose() * v_W;
    f_B -= D_.cwiseProduct(v_B) + C_.cwiseProduct(v_B.cwiseAbs().cwiseProduct(v_B));

    dx.segment<3>(kP) = v_W;
    dx.segment<3>(kV) = R_WB * f_B / mass_ + Vector3d(0, 0, -kGravity_mps2);
    const Quaterniond q_dot = q_raw * Quaterniond(0, w_B.x(), w_B.y(), w_B.z());
    dx.segment<4>(kQ) << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();
    dx.segment<3>(kW) = I_inv_ * (tau_B - w_B.cross(I_ * w_B));
    return dx;
  }

  /// One classical RK4 step of length h; the quaternion is renormalised after the step.
  void rk4Step(VectorXd* x, const std::vector<double>& sigma, double h) const {
    const VectorXd k1 = derivative(*x, sigma);
    const VectorXd k2 = derivative(*x + 0.5 * h * k1, sigma);
    const VectorXd k3 = derivative(*x + 0.5 * h * k2, sigma);
    const VectorXd k4 = derivative(*x + h * k3, sigma);
    *x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x->segment<4>(kQ).normalize();
  }

 private:
  double mass_;
  Matrix3d I_, I_inv_;
  Vector3d D_, C_;
  std::vector<RefRotor> rotors_;
};

// ---------------------------------------------------------------------------------------
// Flight plan and the two flights.

/// Start state and the open-loop commands, one per kSegment_s from t = 0.
struct FlightPlan {
  BodyState initial;
  std::vector<double> omega0_radps;
  std::vector<std::vector<double>> commands;
};

/// Tick counts of a flight at a physics rate (Time is an integer tick count, STYLE.md 8).
struct Ticks {
  explicit Ticks(double rate_hz)
      : dt_s(1.0 / rate_hz),
        flight(std::llround(kFlight_s * rate_hz)),
        compare(std::llround(kCompareEvery_s * rate_hz)),
        segment(std::llround(kSegment_s * rate_hz)) {}
  double dt_s;
  int64_t flight, compare, segment;
};

/// The command that takes effect at this tick, or null.
const std::vector<double>* commandAt(const FlightPlan& plan, const Ticks& t, int64_t tick) {
  if (tick % t.segment != 0) return nullptr;
  const size_t k = static_cast<size_t>(tick / t.segment);
  return k < plan.commands.size() ? &plan.commands[k] : nullptr;
}

/// The state at a comparison time.
struct Sample {
  Vector3d p_W, v_W, w_B;
  Quaterniond q_WB;
};

/// The reference flight, RK4 with `substeps` steps per tick of a kRateHz clock.
std::vector<Sample> flyReference(const VehicleConfig& config, const FlightPlan& plan,
                                 const ReferenceOptions& options, int substeps) {
  const ReferenceModel model(config, options);
  const Ticks t(kRateHz);
  VectorXd x = model.pack(plan.initial, plan.omega0_radps);
  std::vector<double> sigma(config.rotors.size(), 0.0);
  std::vector<Sample> out;
  const double h = t.dt_s / substeps;
  for (int64_t tick = 0; tick < t.flight; ++tick) {
    if (const auto* cmd = commandAt(plan, t, tick)) sigma = *cmd;
    for (int i = 0; i < substeps; ++i) model.rk4Step(&x, sigma, h);
    if ((tick + 1) % t.compare == 0) {
      out.push_back({x.segment<3>(kP), x.segment<3>(kV), x.segment<3>(kW),
                     ReferenceModel::attitude(x)});
    }
  }
  return out;
}

/// The engine's flight: a World with ground off, one vehicle, commands set before the step
/// of the tick they belong to.
std::vector<Sample> flyEngine(const VehicleConfig& config, const FlightPlan& plan,
                              double rate_hz = kRateHz) {
  const Ticks t(rate_hz);
  WorldConfig wc;
  wc.rate_hz = rate_hz;
  wc.gravity_mps2 = kGravity_mps2;
  wc.ground = false;
  World world(wc);
  Vehicle& v = world.vehicle(world.addVehicle(buildVehicle(config, t.dt_s)));
  v.setState(plan.initial);
  v.setRotorSpeeds(plan.omega0_radps);
  std::vector<Sample> out;
  for (int64_t tick = 0; tick < t.flight; ++tick) {
    if (const auto* cmd = commandAt(plan, t, tick)) v.setMotorCommands(*cmd);
    world.step();
    if (world.tick() % t.compare == 0) {
      const BodyState s = v.state();
      out.push_back({s.p_WB, s.v_WB_W, s.w_WB_B, s.q_WB});
    }
  }
  return out;
}

double angleBetween_deg(const Quaterniond& a, const Quaterniond& b) {
  const Quaterniond d = a.conjugate() * b;
  return radToDeg(2.0 * std::atan2(d.vec().norm(), std::abs(d.w())));
}

/// Largest differences between two sampled flights.
struct Errors {
  double position_m = 0;
  double attitude_deg = 0;
  double velocity_mps = 0;
  double rate_radps = 0;
};

Errors compare(const std::vector<Sample>& ref, const std::vector<Sample>& eng) {
  EXPECT_EQ(ref.size(), eng.size());
  Errors e;
  for (size_t k = 0; k < std::min(ref.size(), eng.size()); ++k) {
    e.position_m = std::max(e.position_m, (ref[k].p_W - eng[k].p_W).norm());
    e.attitude_deg = std::max(e.attitude_deg, angleBetween_deg(ref[k].q_WB, eng[k].q_WB));
    e.velocity_mps = std::max(e.velocity_mps, (ref[k].v_W - eng[k].v_W).norm());
    e.rate_radps = std::max(e.rate_radps, (ref[k].w_B - eng[k].w_B).norm());
  }
  return e;
}

/// How much the flight actually manoeuvres: the largest attitude change from the start,
/// the largest body rate and the largest distance travelled, over the samples.
struct Excursion {
  double attitude_deg = 0;
  double rate_radps = 0;
  double distance_m = 0;
};

Excursion excursion(const FlightPlan& plan, const std::vector<Sample>& flight) {
  Excursion x;
  for (const Sample& s : flight) {
    x.attitude_deg = std::max(x.attitude_deg, angleBetween_deg(plan.initial.q_WB, s.q_WB));
    x.rate_radps = std::max(x.rate_radps, s.w_B.norm());
    x.distance_m = std::max(x.distance_m, (s.p_W - plan.initial.p_WB).norm());
  }
  return x;
}

std::string describe(const Errors& e) {
  std::ostringstream os;
  os << std::setprecision(4) << "position " << 1000 * e.position_m << " mm, attitude "
     << e.attitude_deg << " deg, velocity " << 1000 * e.velocity_mps << " mm/s, rate "
     << e.rate_radps << " rad/s";
  return os.str();
}

void record(const std::string& prefix, const Errors& e) {
  std::ostringstream pos, att;
  pos << std::setprecision(6) << 1000 * e.position_m;
  att << std::setprecision(6) << e.attitude_deg;
  ::testing::Test::RecordProperty(prefix + "_max_position_error_mm", pos.str());
  ::testing::Test::RecordProperty(prefix + "_max_attitude_error_deg", att.str());
}

// ---------------------------------------------------------------------------------------
// Airframes and manoeuvres.

/// Throttles that would give the total thrust along body z and the moment tau_B in steady
/// state (rotor axes taken as tilted, motor lag and rotor gyroscopics ignored): the
/// minimum-norm W^2 of the static allocation, then sigma from the command map. It only
/// shapes the manoeuvre; the comparison does not depend on how good it is.
std::vector<double> mix(const VehicleConfig& c, double thrust_N, const Vector3d& tau_B) {
  const int n = static_cast<int>(c.rotors.size());
  Eigen::MatrixXd A(4, n);
  for (int i = 0; i < n; ++i) {
    const RotorConfig& r = c.rotors[i];
    const Vector3d a = r.axis_B.normalized();
    const double s = r.spin == Spin::kCcw ? 1.0 : -1.0;
    A(0, i) = r.motor.kf_Ns2 * a.z();
    A.block<3, 1>(1, i) = r.motor.kf_Ns2 * r.p_BR_B.cross(a) - s * r.motor.km_Nms2 * a;
  }
  const Eigen::Vector4d wrench(thrust_N, tau_B.x(), tau_B.y(), tau_B.z());
  const VectorXd w2 = A.completeOrthogonalDecomposition().solve(wrench);
  std::vector<double> sigma(n);
  for (int i = 0; i < n; ++i) {
    const MotorConfig& m = c.rotors[i].motor;
    const double w = std::sqrt(std::max(0.0, w2(i)));
    sigma[i] = std::clamp((w - m.omega_b_radps) / m.cr_radps, 0.0, 1.0);
  }
  return sigma;
}

/// Steady speeds for the same wrench, clamped to each motor's range.
std::vector<double> steadySpeeds(const VehicleConfig& c, const std::vector<double>& sigma) {
  std::vector<double> w(sigma.size());
  for (size_t i = 0; i < sigma.size(); ++i) {
    const MotorConfig& m = c.rotors[i].motor;
    w[i] = std::clamp(m.cr_radps * sigma[i] + m.omega_b_radps, m.omega_min_radps,
                      m.omega_max_radps);
  }
  return w;
}

MotorConfig baseMotor() {
  MotorConfig m;
  m.kf_Ns2 = 6.0e-6;
  m.km_Nms2 = 3.6e-7;
  m.tau_up_s = 0.014;
  m.tau_down_s = 0.027;
  m.omega_min_radps = 60;
  m.omega_max_radps = 1150;
  m.cr_radps = 1000;
  m.omega_b_radps = 90;
  m.rotor_inertia_kgm2 = 3.0e-5;
  return m;
}

/// An irregular pentacopter: hubs at uneven radii, angles and heights; two axes tilted a
/// few degrees; three cw and two ccw; each motor with its own constants; a full inertia
/// tensor with products of inertia.
VehicleConfig irregularAirframe() {
  VehicleConfig c;
  c.name = "rk4-irregular";
  c.source = "made up for the RK4 cross-check";
  c.mass_kg = 1.32;
  c.inertia_kgm2 << 0.0231, -0.0014, 0.0009,  //
      -0.0014, 0.0268, -0.0006,               //
      0.0009, -0.0006, 0.0417;
  c.collision.box_m = Vector3d(0.45, 0.45, 0.12);
  c.drag_linear_Nspm = Vector3d(0.11, 0.16, 0.27);
  c.drag_quadratic_Nspm2 = Vector3d(0.015, 0.02, 0.04);

  struct Spec {
    Vector3d r_B;
    Vector3d tilt_axis;  // tilt of the thrust axis about this body axis ...
    double tilt_deg;     // ... by this much
    Spin spin;
    double kf_scale, km_scale, J_scale, tau_scale;
  };
  const std::vector<Spec> specs = {
      {{0.19, -0.11, 0.021}, Vector3d::UnitX(), 4.0, Spin::kCcw, 1.00, 1.00, 1.00, 1.00},
      {{-0.04, -0.22, 0.034}, Vector3d::UnitX(), 0.0, Spin::kCw, 0.93, 1.08, 0.90, 1.10},
      {{-0.21, 0.02, 0.012}, Vector3d::UnitY(), -3.0, Spin::kCcw, 1.06, 0.95, 1.15, 0.92},
      {{-0.03, 0.23, 0.027}, Vector3d::UnitX(), 0.0, Spin::kCw, 0.97, 1.03, 1.00, 1.05},
      {{0.15, 0.14, 0.018}, Vector3d::UnitX(), 0.0, Spin::kCw, 1.04, 0.98, 1.05, 0.96},
  };
  for (const Spec& s : specs) {
    RotorConfig r;
    r.p_BR_B = s.r_B;
    r.axis_B = Eigen::AngleAxisd(degToRad(s.tilt_deg), s.tilt_axis) * Vector3d::UnitZ();
    r.spin = s.spin;
    r.motor = baseMotor();
    r.motor.kf_Ns2 *= s.kf_scale;
    r.motor.km_Nms2 *= s.km_scale;
    r.motor.rotor_inertia_kgm2 *= s.J_scale;
    r.motor.tau_up_s *= s.tau_scale;
    r.motor.tau_down_s *= s.tau_scale;
    c.rotors.push_back(r);
  }
  return c;
}

/// A symmetric quad-x with numbers like the shipped iris (vehicles/iris.yaml).
VehicleConfig symmetricQuad() {
  VehicleConfig c;
  c.name = "rk4-symmetric";
  c.source = "iris-like, for the RK4 cross-check";
  c.mass_kg = 1.5;
  c.inertia_kgm2 = Vector3d(0.029125, 0.029125, 0.055225).asDiagonal();
  c.collision.box_m = Vector3d(0.47, 0.47, 0.11);
  c.drag_linear_Nspm = Vector3d(0.1, 0.1, 0.1);
  MotorConfig m;
  m.kf_Ns2 = 5.84e-6;
  m.km_Nms2 = 3.504e-7;
  m.tau_up_s = 0.0125;
  m.tau_down_s = 0.025;
  m.omega_min_radps = 0;
  m.omega_max_radps = 1100;
  m.cr_radps = 1100;
  m.omega_b_radps = 0;
  m.rotor_inertia_kgm2 = 2.74e-5;
  const std::vector<std::pair<Vector3d, Spin>> hubs = {
      {{0.13, -0.22, 0.023}, Spin::kCcw},
      {{-0.13, 0.20, 0.023}, Spin::kCcw},
      {{0.13, 0.22, 0.023}, Spin::kCw},
      {{-0.13, -0.20, 0.023}, Spin::kCw},
  };
  for (const auto& [p, spin] : hubs) {
    RotorConfig r;
    r.p_BR_B = p;
    r.spin = spin;
    r.motor = m;
    c.rotors.push_back(r);
  }
  return c;
}

/// Offsets of the start rotor speeds from a plain hover, rad/s: even and odd channels.
struct RotorOffsets {
  double even_radps = 15.0;
  double odd_radps = 8.0;
};

/// The flight: six 0.5 s segments of (thrust / weight, body angular acceleration): a roll
/// doublet, a pitch doublet a segment later, and a yaw turn that is started and stopped, so
/// the body turns by tens of degrees at up to about 1 rad/s and drifts sideways, without
/// tumbling.
/// The moments are I alpha through the static mixer, so the actual accelerations differ
/// somewhat (motor lag, rotor gyroscopics, w x I w), which is fine: both flights see the
/// same commands. Starts tilted, turning and moving, the rotors off their first command.
FlightPlan manoeuvre(const VehicleConfig& c, RotorOffsets offsets = {}) {
  struct Segment {
    double thrust_over_weight;
    Vector3d alpha_B;  // rad/s^2
  };
  const std::vector<Segment> segments = {
      {1.00, {1.8, 0.0, 1.2}},    {1.04, {-1.8, -1.6, 0.0}}, {0.98, {-1.8, 1.6, 0.0}},
      {1.05, {1.8, 1.6, 0.0}},    {0.96, {0.0, -1.6, 0.0}},  {1.02, {0.0, 0.0, -1.2}},
  };
  const double weight_N = c.mass_kg * kGravity_mps2;

  FlightPlan plan;
  plan.initial.p_WB = Vector3d(3.0, -2.0, 50.0);
  plan.initial.v_WB_W = Vector3d(0.6, -0.3, 0.2);
  plan.initial.q_WB = quatFromEuler(degToRad(7), degToRad(-5), degToRad(35));
  plan.initial.w_WB_B = Vector3d(-0.08, 0.06, 0.15);
  for (const Segment& s : segments) {
    plan.commands.push_back(
        mix(c, s.thrust_over_weight * weight_N, c.inertia_kgm2 * s.alpha_B));
  }
  // Rotors start near a plain hover, a little off, so the first command is a step.
  plan.omega0_radps = steadySpeeds(c, mix(c, 0.97 * weight_N, Vector3d::Zero()));
  for (size_t i = 0; i < plan.omega0_radps.size(); ++i) {
    plan.omega0_radps[i] += i % 2 == 0 ? offsets.even_radps : offsets.odd_radps;
  }
  return plan;
}

// ---------------------------------------------------------------------------------------

TEST(Rk4Reference, AirframeIsPhysical) {
  // The made-up inertia must be one a rigid body can have: positive definite, and each
  // principal moment no larger than the sum of the other two.
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(irregularAirframe().inertia_kgm2);
  const Vector3d I = eig.eigenvalues();
  EXPECT_GT(I.minCoeff(), 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_LE(I(k), I((k + 1) % 3) + I((k + 2) % 3));
}

TEST(Rk4Reference, StepIsConverged) {
  // GIVEN the irregular flight integrated at h = 0.25 ms (the step the cross-checks use)
  // and at h = 0.05 ms
  const VehicleConfig c = irregularAirframe();
  const FlightPlan plan = manoeuvre(c);
  const std::vector<Sample> coarse = flyReference(c, plan, {}, kRk4Substeps);
  const std::vector<Sample> fine = flyReference(c, plan, {}, 5 * kRk4Substeps);
  // THEN the two agree far below the engine tolerances.
  const Errors e = compare(fine, coarse);
  std::cout << "RK4 h=0.25ms vs h=0.05ms: " << describe(e) << "\n";
  EXPECT_LT(e.position_m, 1e-3 * kPositionTol_m);
  EXPECT_LT(e.attitude_deg, 1e-3 * kAttitudeTol_deg);
}

TEST(Rk4CrossCheck, IrregularAirframeFollowsNewtonEuler) {
  // GIVEN an irregular pentacopter with tilted rotors and a full inertia tensor, started at
  // 50 m tilted, turning and moving, with ground off
  const VehicleConfig c = irregularAirframe();
  const FlightPlan plan = manoeuvre(c);

  // WHEN the engine and the RK4 reference fly the same open-loop commands for 3 s
  const std::vector<Sample> eng = flyEngine(c, plan);
  const std::vector<Sample> ref = flyReference(c, plan, {}, kRk4Substeps);

  // THEN the flight really manoeuvres ...
  const Excursion x = excursion(plan, ref);
  std::cout << "irregular excursion: attitude " << x.attitude_deg << " deg, rate "
            << x.rate_radps << " rad/s, distance " << x.distance_m << " m\n";
  EXPECT_GT(x.attitude_deg, 20.0);
  EXPECT_GT(x.rate_radps, 0.7);
  EXPECT_LT(x.rate_radps, 4.0);  // not a tumble
  EXPECT_GT(x.distance_m, 1.0);

  // ... and the engine stays on the reference trajectory at every 0.1 s.
  const Errors e = compare(ref, eng);
  std::cout << "irregular engine vs RK4: " << describe(e) << "\n";
  record("irregular", e);
  EXPECT_LT(e.position_m, kPositionTol_m);
  EXPECT_LT(e.attitude_deg, kAttitudeTol_deg);
}

TEST(Rk4CrossCheck, SymmetricQuadFollowsNewtonEuler) {
  // GIVEN an iris-like quad-x, same kind of flight
  const VehicleConfig c = symmetricQuad();
  const FlightPlan plan = manoeuvre(c);

  const std::vector<Sample> eng = flyEngine(c, plan);
  const std::vector<Sample> ref = flyReference(c, plan, {}, kRk4Substeps);

  const Excursion x = excursion(plan, ref);
  std::cout << "symmetric excursion: attitude " << x.attitude_deg << " deg, rate "
            << x.rate_radps << " rad/s, distance " << x.distance_m << " m\n";
  EXPECT_GT(x.attitude_deg, 20.0);
  EXPECT_GT(x.rate_radps, 0.7);
  EXPECT_LT(x.rate_radps, 4.0);

  const Errors e = compare(ref, eng);
  std::cout << "symmetric engine vs RK4: " << describe(e) << "\n";
  record("symmetric", e);
  EXPECT_LT(e.position_m, kPositionTol_m);
  EXPECT_LT(e.attitude_deg, kAttitudeTol_deg);
}

TEST(Rk4CrossCheck, ComparisonDetectsAWrongModel) {
  // GIVEN the irregular flight, and reference models that are each wrong in one term
  const VehicleConfig c = irregularAirframe();
  const FlightPlan plan = manoeuvre(c);
  const std::vector<Sample> eng = flyEngine(c, plan);

  ReferenceOptions flipped;
  flipped.flip_spin_channel = 3;
  ReferenceOptions no_gyro;
  no_gyro.rotor_gyroscopic = false;
  ReferenceOptions diagonal;
  diagonal.diagonal_inertia = true;

  // WHEN each is compared with the engine
  const Errors e_flip = compare(flyReference(c, plan, flipped, kRk4Substeps), eng);
  const Errors e_gyro = compare(flyReference(c, plan, no_gyro, kRk4Substeps), eng);
  const Errors e_diag = compare(flyReference(c, plan, diagonal, kRk4Substeps), eng);
  std::cout << "rotor 3 spin flipped in reference: " << describe(e_flip) << "\n";
  std::cout << "rotor gyroscopic dropped in reference: " << describe(e_gyro) << "\n";
  std::cout << "products of inertia dropped in reference: " << describe(e_diag) << "\n";
  record("flipped_spin", e_flip);
  record("no_gyroscopic", e_gyro);
  record("diagonal_inertia", e_diag);

  // THEN the comparison fails, well beyond the tolerances: the test is not vacuous.
  EXPECT_GT(e_flip.attitude_deg, 4 * kAttitudeTol_deg);
  EXPECT_GT(e_flip.position_m, kPositionTol_m);
  EXPECT_GT(e_gyro.attitude_deg, 4 * kAttitudeTol_deg);
  EXPECT_GT(e_gyro.position_m, 4 * kPositionTol_m);
  EXPECT_GT(e_diag.attitude_deg, 2 * kAttitudeTol_deg);
  EXPECT_GT(e_diag.position_m, 2 * kPositionTol_m);
}

TEST(Rk4CrossCheck, ResidualIsFirstOrderInDt) {
  // GIVEN the symmetric quad started with a rotor-speed imbalance that pitches it at about
  // 2.7 rad/s^2 from t = 0. The engine applies each tick's wrench at the rotor speeds of the
  // end of the tick, a lead of dt/2 that biases the body rates by (dt/2) (alpha(t) -
  // alpha(0)); with a large alpha(0) that bias drifts the attitude all flight long, and at
  // 1 kHz the position error is beyond kPositionTol_m.
  const VehicleConfig c = symmetricQuad();
  const FlightPlan plan = manoeuvre(c, {20.0, -12.0});
  const std::vector<Sample> ref = flyReference(c, plan, {}, kRk4Substeps);

  // WHEN the engine flies it at 1, 2 and 4 kHz
  std::vector<Errors> e;
  for (double rate_hz : {1000.0, 2000.0, 4000.0}) {
    e.push_back(compare(ref, flyEngine(c, plan, rate_hz)));
    std::cout << "imbalanced start, engine at " << rate_hz
              << " Hz vs RK4: " << describe(e.back()) << "\n";
  }
  record("imbalanced_1kHz", e[0]);

  // THEN the error halves with dt: the engine converges to the same physics, and what is
  // left is the integration order of its tick, not a wrong term or sign.
  for (size_t k = 1; k < e.size(); ++k) {
    EXPECT_NEAR(e[k - 1].position_m / e[k].position_m, 2.0, 0.2);
    EXPECT_NEAR(e[k - 1].attitude_deg / e[k].attitude_deg, 2.0, 0.2);
  }
}

}  // namespace
}  // namespace quadsim
