// Rotor on its own: command map, first-order motor, thrust/torque models and the wrench
// it puts on the body (DESIGN.md §3-§4), each against its closed form.
#include "engine/physics/rotor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace quadsim {
namespace {

constexpr double kDt = 1e-3;
constexpr double kTwoPi = 2 * std::numbers::pi;

// A rotor with round numbers; every test changes only what it looks at.
RotorConfig simpleRotor() {
  RotorConfig r;
  r.p_BR_B = Eigen::Vector3d(0.1, -0.2, 0.05);
  r.axis_B = Eigen::Vector3d::UnitZ();
  r.spin = Spin::kCcw;
  MotorConfig& m = r.motor;
  m.thrust_model = ThrustModel::kQuadratic;
  m.kf_Ns2 = 6e-6;
  m.km_Nms2 = 4e-7;
  m.tau_up_s = 0.02;
  m.tau_down_s = 0.05;
  m.omega_min_radps = 0;
  m.omega_max_radps = 1000;
  m.cr_radps = 1000;
  m.omega_b_radps = 0;
  m.rotor_inertia_kgm2 = 0;
  return r;
}

// Relative error, safe at zero.
double relErr(double got, double want) {
  return std::abs(got - want) / std::max(std::abs(want), 1e-300);
}

// Tests of command map.

TEST(RotorCommand, SpeedIsAffineInThrottleAndClamped) {
  RotorConfig c = simpleRotor();
  c.motor.cr_radps = 1000;
  c.motor.omega_b_radps = 50;
  c.motor.omega_min_radps = 100;
  c.motor.omega_max_radps = 900;
  Rotor r(c, kDt);

  r.setCommand(0.0);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 100.0);  // 50 is below omega_min
  r.setCommand(0.04);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 100.0);  // 90 is below omega_min
  r.setCommand(0.5);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 550.0);  // 1000 * 0.5 + 50
  r.setCommand(0.8);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 850.0);
  r.setCommand(0.9);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 900.0);  // 950 is above omega_max
}

TEST(RotorCommand, ThrottleIsClampedToUnitIntervalAndNanIsZero) {
  RotorConfig c = simpleRotor();
  c.motor.cr_radps = 800;
  c.motor.omega_b_radps = 100;
  c.motor.omega_max_radps = 2000;  // so only the throttle clamp acts
  Rotor r(c, kDt);

  r.setCommand(1.7);
  EXPECT_EQ(r.state().sigma, 1.0);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 900.0);
  r.setCommand(-0.3);
  EXPECT_EQ(r.state().sigma, 0.0);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 100.0);
  r.setCommand(0.25);
  r.setCommand(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(r.state().sigma, 0.0);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 100.0);
  r.setCommand(std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.state().sigma, 1.0);
}

// Tests of first-order motor.

TEST(RotorMotor, StepUpFollowsExponentialWithTauUp) {
  // GIVEN a rotor at rest and a step command to 600 rad/s
  RotorConfig c = simpleRotor();
  Rotor r(c, kDt);
  r.setCommand(0.6);
  const double target = 600.0;
  const double tau = c.motor.tau_up_s;
  // WHEN it advances n steps THEN Omega(t) = Omega_cmd (1 - exp(-t / tau_up)).
  // The exact discrete solution differs from the closed form only by rounding
  // (~n ulps), far below 1e-9.
  for (int n = 1; n <= 200; ++n) {
    r.advance();
    const double t = n * kDt;
    const double want = target * (1 - std::exp(-t / tau));
    ASSERT_LT(relErr(r.state().omega_radps, want), 1e-9) << "n = " << n;
  }
  // A wrong time constant (tau_down) would give 600 (1 - e^-4) vs 600 (1 - e^-10): far off.
  EXPECT_GT(r.state().omega_radps, 599.9);
}

TEST(RotorMotor, SlowingDownUsesTauDown) {
  RotorConfig c = simpleRotor();
  Rotor r(c, kDt);
  r.setSpeed(900);
  r.setCommand(0.3);  // 300 rad/s
  const double tau = c.motor.tau_down_s;
  for (int n = 1; n <= 100; ++n) {
    r.advance();
    const double t = n * kDt;
    const double want = 300 + (900 - 300) * std::exp(-t / tau);
    ASSERT_LT(relErr(r.state().omega_radps, want), 1e-9) << "n = " << n;
  }
  // With tau_up (0.02 s) it would be 300 + 600 e^-5 = 304.0 instead of 300 + 600 e^-2 = 381.2.
  EXPECT_NEAR(r.state().omega_radps, 300 + 600 * std::exp(-2.0), 1e-6);
}

TEST(RotorMotor, ZeroTimeConstantIsInstantaneous) {
  RotorConfig c = simpleRotor();
  c.motor.tau_up_s = 0;
  c.motor.tau_down_s = 0;
  Rotor r(c, kDt);
  r.setCommand(0.7);
  r.advance();
  EXPECT_DOUBLE_EQ(r.state().omega_radps, 700.0);
  EXPECT_DOUBLE_EQ(r.state().omega_dot_radps2, 700.0 / kDt);
  r.setCommand(0.2);
  r.advance();
  EXPECT_DOUBLE_EQ(r.state().omega_radps, 200.0);
  EXPECT_DOUBLE_EQ(r.state().omega_dot_radps2, -500.0 / kDt);
}

TEST(RotorMotor, OmegaDotIsTheMeanAccelerationOfTheStep) {
  RotorConfig c = simpleRotor();
  Rotor r(c, kDt);
  r.setCommand(0.8);
  for (int n = 0; n < 30; ++n) {
    const double before = r.state().omega_radps;
    r.advance();
    ASSERT_DOUBLE_EQ(r.state().omega_dot_radps2, (r.state().omega_radps - before) / kDt);
    ASSERT_GT(r.state().omega_dot_radps2, 0);
  }
  r.setCommand(0.0);
  const double before = r.state().omega_radps;
  r.advance();
  EXPECT_DOUBLE_EQ(r.state().omega_dot_radps2, (r.state().omega_radps - before) / kDt);
  EXPECT_LT(r.state().omega_dot_radps2, 0);
  // setSpeed is a state reset, not an acceleration.
  r.setSpeed(123);
  EXPECT_EQ(r.state().omega_dot_radps2, 0);
}

// Tests of thrust and torque.

TEST(RotorThrust, QuadraticModel) {
  RotorConfig c = simpleRotor();
  Rotor r(c, kDt);
  for (double w : {0.0, 150.0, 793.6, 1000.0}) {
    r.setSpeed(w);
    EXPECT_NEAR(r.thrust_N(), 6e-6 * w * w, 1e-15 * (1 + w * w));
    EXPECT_NEAR(r.torque_Nm(), 4e-7 * w * w, 1e-16 * (1 + w * w));
  }
}

TEST(RotorThrust, LinearModelUsesLaggedThrottleAndIsZeroBelowIt) {
  RotorConfig c = simpleRotor();
  MotorConfig& m = c.motor;
  m.thrust_model = ThrustModel::kLinear;
  m.a_N = 12.0;
  m.b_N = 0.5;
  m.c_Nm = 0.3;
  m.d_Nm = 0.01;
  m.cr_radps = 800;
  m.omega_b_radps = 100;
  Rotor r(c, kDt);

  // sigma_eff = (Omega - Omega_b) / cr, from the speed, not the command.
  r.setCommand(1.0);
  r.setSpeed(500);  // sigma_eff = 0.5
  EXPECT_DOUBLE_EQ(r.thrust_N(), 12.0 * 0.5 + 0.5);
  EXPECT_DOUBLE_EQ(r.torque_Nm(), 0.3 * 0.5 + 0.01);
  r.setSpeed(900);  // sigma_eff = 1
  EXPECT_DOUBLE_EQ(r.thrust_N(), 12.5);
  EXPECT_DOUBLE_EQ(r.torque_Nm(), 0.31);
  // At and below omega_b the rotor makes nothing, even with b, d > 0.
  r.setSpeed(100);
  EXPECT_EQ(r.thrust_N(), 0.0);
  EXPECT_EQ(r.torque_Nm(), 0.0);
  r.setSpeed(40);
  EXPECT_EQ(r.thrust_N(), 0.0);
  EXPECT_EQ(r.torque_Nm(), 0.0);
  // Just above: the offset b appears.
  r.setSpeed(100.8);  // sigma_eff = 0.001
  EXPECT_NEAR(r.thrust_N(), 0.012 + 0.5, 1e-12);
}

// Tests of wrench on the body.

TEST(RotorWrench, ThrustAlongAxisAndMomentOfItsPosition) {
  // GIVEN a rotor at p = (0.1, -0.2, 0.05) with no reactive torque and no rotor inertia
  RotorConfig c = simpleRotor();
  c.motor.km_Nms2 = 0;
  Rotor r(c, kDt);
  r.setSpeed(500);
  const double T = 6e-6 * 500 * 500;  // 1.5 N
  Wrench w;
  r.addWrench(Eigen::Vector3d::Zero(), &w);
  // THEN f = T z and tau = p x f = (p_y T, -p_x T, 0), written out by hand.
  EXPECT_NEAR(w.f_B.x(), 0, 1e-15);
  EXPECT_NEAR(w.f_B.y(), 0, 1e-15);
  EXPECT_NEAR(w.f_B.z(), T, 1e-12);
  EXPECT_NEAR(w.tau_B.x(), -0.2 * T, 1e-12);  // right (-y) rotor lifts the right side: -roll
  EXPECT_NEAR(w.tau_B.y(), -0.1 * T, 1e-12);  // front (+x) rotor lifts the nose: -pitch (FLU)
  EXPECT_NEAR(w.tau_B.z(), 0, 1e-15);
}

TEST(RotorWrench, TiltedAxis) {
  RotorConfig c = simpleRotor();
  c.motor.km_Nms2 = 0;
  const double th = 0.3;
  c.axis_B = Eigen::Vector3d(0, -std::sin(th), std::cos(th));  // tilted to the right
  c.p_BR_B = Eigen::Vector3d(0.2, 0, 0);
  Rotor r(c, kDt);
  r.setSpeed(400);
  const double T = 6e-6 * 400 * 400;
  Wrench w;
  r.addWrench(Eigen::Vector3d::Zero(), &w);
  EXPECT_NEAR(w.f_B.y(), -T * std::sin(th), 1e-12);
  EXPECT_NEAR(w.f_B.z(), T * std::cos(th), 1e-12);
  // p x f with p = (0.2, 0, 0), f = (0, fy, fz): (0, -0.2 fz, 0.2 fy).
  EXPECT_NEAR(w.tau_B.x(), 0, 1e-15);
  EXPECT_NEAR(w.tau_B.y(), -0.2 * T * std::cos(th), 1e-12);
  EXPECT_NEAR(w.tau_B.z(), -0.2 * T * std::sin(th), 1e-12);
}

TEST(RotorWrench, ReactiveTorqueOpposesTheRotorSpin) {
  // A ccw rotor (seen from above) pushes the body cw: -km W^2 about +axis; cw gives +.
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    RotorConfig c = simpleRotor();
    c.p_BR_B = Eigen::Vector3d::Zero();
    c.spin = spin;
    Rotor r(c, kDt);
    r.setSpeed(700);
    Wrench w;
    r.addWrench(Eigen::Vector3d::Zero(), &w);
    const double Q = 4e-7 * 700 * 700;
    const double want = spin == Spin::kCcw ? -Q : +Q;
    EXPECT_NEAR(w.tau_B.z(), want, 1e-14) << (spin == Spin::kCcw ? "ccw" : "cw");
    EXPECT_NEAR(w.tau_B.x(), 0, 1e-15);
    EXPECT_NEAR(w.tau_B.y(), 0, 1e-15);
  }
}

TEST(RotorWrench, ReactiveTorqueFollowsATiltedAxis) {
  // Q acts about the rotor axis, not about body z.
  RotorConfig c = simpleRotor();
  c.p_BR_B = Eigen::Vector3d::Zero();
  c.motor.kf_Ns2 = 0;
  c.axis_B = Eigen::Vector3d(1, 0, 0);
  c.spin = Spin::kCw;
  Rotor r(c, kDt);
  r.setSpeed(500);
  Wrench w;
  r.addWrench(Eigen::Vector3d::Zero(), &w);
  EXPECT_NEAR(w.tau_B.x(), +4e-7 * 500 * 500, 1e-14);
  EXPECT_NEAR(w.tau_B.y(), 0, 1e-15);
  EXPECT_NEAR(w.tau_B.z(), 0, 1e-15);
}

TEST(RotorWrench, GyroscopicMoment) {
  // GIVEN a rotor with J_r = 1e-3 kg m^2 at 400 rad/s, no thrust or drag torque, and the
  // body turning at w = (0.3, -0.2, 0.5) rad/s
  // THEN tau = -J_r (w x s W a); with a = z: w x z = (w_y, -w_x, 0), so for ccw (s = +1)
  // tau = -J W (w_y, -w_x, 0) = J W (0.2, 0.3, 0) = (0.08, 0.12, 0); cw flips it.
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    RotorConfig c = simpleRotor();
    c.spin = spin;
    c.motor.kf_Ns2 = 0;
    c.motor.km_Nms2 = 0;
    c.motor.rotor_inertia_kgm2 = 1e-3;
    Rotor r(c, kDt);
    r.setSpeed(400);
    Wrench w;
    r.addWrench(Eigen::Vector3d(0.3, -0.2, 0.5), &w);
    const double s = spin == Spin::kCcw ? 1.0 : -1.0;
    EXPECT_NEAR(w.tau_B.x(), s * 0.08, 1e-14);
    EXPECT_NEAR(w.tau_B.y(), s * 0.12, 1e-14);
    EXPECT_NEAR(w.tau_B.z(), 0, 1e-15);
    EXPECT_EQ(w.f_B, Eigen::Vector3d::Zero());
  }
}

TEST(RotorWrench, AccelerationReaction) {
  // GIVEN a rotor spinning up from rest with J_r = 2e-4 and no aerodynamic torque
  // THEN the body feels -J_r s dW/dt a: a ccw rotor spinning up turns the body cw (-z).
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    RotorConfig c = simpleRotor();
    c.spin = spin;
    c.motor.kf_Ns2 = 0;
    c.motor.km_Nms2 = 0;
    c.motor.rotor_inertia_kgm2 = 2e-4;
    Rotor r(c, kDt);
    r.setCommand(1.0);
    r.advance();
    const double w_dot = r.state().omega_dot_radps2;
    // First step of the exact solution: 1000 (1 - e^{-dt/tau_up}) / dt.
    EXPECT_NEAR(w_dot, 1000 * (1 - std::exp(-kDt / 0.02)) / kDt, 1e-9);
    Wrench w;
    r.addWrench(Eigen::Vector3d::Zero(), &w);
    const double s = spin == Spin::kCcw ? 1.0 : -1.0;
    EXPECT_NEAR(w.tau_B.z(), -2e-4 * s * w_dot, 1e-12);
    EXPECT_NEAR(w.tau_B.x(), 0, 1e-15);
    EXPECT_NEAR(w.tau_B.y(), 0, 1e-15);
  }
}

TEST(RotorWrench, AddsToWhatIsAlreadyThere) {
  RotorConfig c = simpleRotor();
  Rotor r(c, kDt);
  r.setSpeed(500);
  Wrench one;
  r.addWrench(Eigen::Vector3d::Zero(), &one);
  Wrench two;
  two.f_B = Eigen::Vector3d(1, 2, 3);
  two.tau_B = Eigen::Vector3d(-1, 0.5, 4);
  r.addWrench(Eigen::Vector3d::Zero(), &two);
  EXPECT_TRUE(two.f_B.isApprox(one.f_B + Eigen::Vector3d(1, 2, 3), 1e-14));
  EXPECT_TRUE(two.tau_B.isApprox(one.tau_B + Eigen::Vector3d(-1, 0.5, 4), 1e-14));
}

// Tests of rotor angle.

TEST(RotorAngle, AdvancesBySpinTimesMeanSpeedAndWraps) {
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    RotorConfig c = simpleRotor();
    c.spin = spin;
    const double s = spinSign(spin);
    Rotor r(c, kDt);
    // One step of a spin-up: the angle uses the mean of the speeds before and after.
    r.setCommand(1.0);
    r.advance();
    const double w1 = r.state().omega_radps;
    double want = std::fmod(s * 0.5 * (0 + w1) * kDt + kTwoPi, kTwoPi);
    EXPECT_NEAR(r.state().angle_rad, want, 1e-12);

    // Constant speed for 1000 steps: 300 rad/s * 1 s = 47.7 turns; the angle stays wrapped.
    r.setSpeed(300);
    r.setCommand(0.3);
    double unwrapped = r.state().angle_rad;
    for (int n = 0; n < 1000; ++n) {
      r.advance();
      unwrapped += s * 300 * kDt;
      const double a = r.state().angle_rad;
      ASSERT_GE(a, 0.0);
      ASSERT_LT(a, kTwoPi);
    }
    want = std::fmod(std::fmod(unwrapped, kTwoPi) + kTwoPi, kTwoPi);
    // 1000 fmods of numbers below 2 pi + 0.3 each round off ~1e-16: 1e-9 is generous,
    // and a wrong sense (cw counted as ccw) would be off by up to pi.
    EXPECT_NEAR(r.state().angle_rad, want, 1e-9) << (s > 0 ? "ccw" : "cw");
  }
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// Tests of a motor fault's effect applied in the rotor pipeline (faults/ decides the
// effect; these check that the rotor applies it exactly).

RotorFaultEffect healthy(double sigma) {
  RotorFaultEffect e;
  e.sigma = sigma;
  return e;
}

TEST(RotorFault, AppliedThrottleReplacesTheCommandButTheCommandIsKept) {
  Rotor r(simpleRotor(), kDt);
  r.setCommand(0.8);
  r.setFault(healthy(0.3));  // e.g. stuck at 0.3
  r.advance();
  EXPECT_DOUBLE_EQ(r.state().sigma, 0.8);
  EXPECT_DOUBLE_EQ(r.state().sigma_applied, 0.3);
  EXPECT_DOUBLE_EQ(r.commandedSpeed(), 300.0);
  r.clearFault();
  r.advance();
  EXPECT_DOUBLE_EQ(r.state().sigma_applied, 0.8);
}

TEST(RotorFault, LossScalesThrustAndTorqueExactly) {
  Rotor healthy_rotor(simpleRotor(), kDt), lossy(simpleRotor(), kDt);
  healthy_rotor.setSpeed(600);
  lossy.setSpeed(600);
  RotorFaultEffect e = healthy(0);
  e.thrust_scale = 0.6;
  e.torque_scale = 0.6;
  lossy.setFault(e);
  Wrench a, b;
  healthy_rotor.addWrench(Eigen::Vector3d::Zero(), &a);
  lossy.addWrench(Eigen::Vector3d::Zero(), &b);
  EXPECT_NEAR(b.f_B.z(), 0.6 * a.f_B.z(), 1e-12);
  EXPECT_NEAR(b.tau_B.z(), 0.6 * a.tau_B.z(), 1e-15);
  EXPECT_NEAR(b.tau_B.x(), 0.6 * a.tau_B.x(), 1e-15);
}

TEST(RotorFault, LimitCapsTheSpeed) {
  Rotor r(simpleRotor(), kDt);
  r.setCommand(1.0);
  RotorFaultEffect e = healthy(1.0);
  e.omega_max_radps = 400;
  r.setFault(e);
  for (int i = 0; i < 2000; ++i) r.advance();
  EXPECT_NEAR(r.state().omega_radps, 400, 1e-9);
}

TEST(RotorFault, LagScalesTheTimeConstant) {
  // tau_up 0.02 s x 3 = 0.06 s: after 60 ticks the speed is 1 - e^{-1} of the command.
  Rotor r(simpleRotor(), kDt);
  r.setCommand(0.5);
  RotorFaultEffect e = healthy(0.5);
  e.tau_scale = 3;
  r.setFault(e);
  for (int i = 0; i < 60; ++i) r.advance();
  EXPECT_NEAR(r.state().omega_radps, 500 * (1 - std::exp(-1.0)), 1e-9);
}

TEST(RotorFault, ReversedRotorPushesDownAndFlipsItsTorque) {
  Rotor r(simpleRotor(), kDt);
  RotorFaultEffect e = healthy(0.5);
  e.reversed = true;
  r.setCommand(0.5);
  r.setFault(e);
  for (int i = 0; i < 3000; ++i) r.advance();
  EXPECT_NEAR(r.state().omega_radps, -500, 1e-6);
  const double kf = 6e-6, km = 4e-7;
  EXPECT_NEAR(r.thrust_N(), -kf * 500 * 500, 1e-9);
  Wrench w;
  r.addWrench(Eigen::Vector3d::Zero(), &w);
  EXPECT_NEAR(w.f_B.z(), -kf * 500 * 500, 1e-9);
  // ccw rotor normally gives -km W^2 about +z; turning backwards it gives +km W^2.
  EXPECT_NEAR(w.tau_B.z(), km * 500 * 500, 1e-9);
}

TEST(RotorFault, ImbalanceIsARadialForceTurningWithTheRotor) {
  Rotor r(simpleRotor(), kDt);
  RotorFaultEffect e = healthy(0);
  e.imbalance_N = 0.5;
  r.setFault(e);
  r.setSpeed(0);
  Wrench w;
  r.addWrench(Eigen::Vector3d::Zero(), &w);  // angle 0, no thrust
  EXPECT_NEAR(w.f_B.norm(), 0.5, 1e-12);
  EXPECT_NEAR(w.f_B.z(), 0, 1e-12);  // in the rotor plane
  EXPECT_NEAR(w.tau_B.x(), (simpleRotor().p_BR_B.cross(w.f_B)).x(), 1e-12);
  // A quarter turn later the force has turned a quarter turn about the axis.
  const Eigen::Vector3d f0 = w.f_B;
  r.setFault(healthy(0.5));
  r.setSpeed(100);
  for (int i = 0; i < 200 && r.state().angle_rad < kTwoPi / 4; ++i) r.advance();
  const double angle = r.state().angle_rad;
  r.setSpeed(0);
  r.setFault(e);
  Wrench w2;
  r.addWrench(Eigen::Vector3d::Zero(), &w2);
  EXPECT_NEAR(std::acos(std::clamp(f0.normalized().dot(w2.f_B.normalized()), -1.0, 1.0)), angle, 1e-9);
}

}  // namespace
}  // namespace quadsim
