// The whole World (rotors, wrench, one Bullet step per tick) against closed forms of rigid
// body motion: hover, free fall, drag, torque-free rotation, rotor torques, contacts
// (DESIGN.md §2-§4, §8).
#include "engine/physics/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "engine/core/body_state.h"
#include "engine/core/euler.h"
#include "tests/test_vehicles.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace {

constexpr double kG = 9.80665;

VehicleConfig iris() { return test::shippedVehicle("iris"); }

WorldConfig worldConfig(double gravity_mps2, bool ground) {
  WorldConfig w;
  w.gravity_mps2 = gravity_mps2;
  w.ground = ground;
  return w;
}

// A rotorless rigid body: mass 1 kg, the given inertia, a small box, no drag.
VehicleConfig bareBody(const Eigen::Matrix3d& I_B) {
  VehicleConfig v;
  v.name = "bare";
  v.mass_kg = 1.0;
  v.inertia_kgm2 = I_B;
  v.collision.box_m = Eigen::Vector3d(0.2, 0.2, 0.1);
  return v;
}

// A '+' quad without drag or motor lag: ccw rotors on the x axis (channels 0, 1), cw rotors
// on the y axis (2, 3), so thrust moments of each pair cancel and only yaw torques remain.
VehicleConfig plusQuad() {
  VehicleConfig v = bareBody(Eigen::Vector3d(0.01, 0.01, 0.02).asDiagonal());
  v.name = "plus";
  MotorConfig m;
  m.kf_Ns2 = 6e-6;
  m.km_Nms2 = 4e-7;
  m.tau_up_s = 0;
  m.tau_down_s = 0;
  m.omega_max_radps = 1000;
  m.cr_radps = 1000;
  const double L = 0.2;
  const std::vector<std::pair<Eigen::Vector3d, Spin>> hubs = {
      {{L, 0, 0}, Spin::kCcw}, {{-L, 0, 0}, Spin::kCcw},
      {{0, L, 0}, Spin::kCw}, {{0, -L, 0}, Spin::kCw}};
  for (const auto& [p, spin] : hubs) {
    RotorConfig r;
    r.p_BR_B = p;
    r.spin = spin;
    r.motor = m;
    v.rotors.push_back(r);
  }
  return v;
}

// Adds a vehicle built from `config` in state `s` and returns it.
Vehicle& add(World& world, const VehicleConfig& config, const BodyState& s) {
  auto v = buildVehicle(config, world.dt_s());
  v->setState(s);
  return world.vehicle(world.addVehicle(std::move(v)));
}

BodyState at(double x, double y, double z) {
  BodyState s;
  s.p_WB = Eigen::Vector3d(x, y, z);
  return s;
}

// Holds every rotor at `omega_radps`: preset speed and the throttle that commands it.
void holdRotors(Vehicle& v, double omega_radps) {
  std::vector<double> speeds(v.rotorCount(), omega_radps);
  std::vector<double> sigma(v.rotorCount(), omega_radps / v.config().rotors[0].motor.cr_radps);
  v.setRotorSpeeds(speeds);
  v.setMotorCommands(sigma);
}

void run(World& world, int steps) {
  for (int i = 0; i < steps; ++i) world.step();
}

// Angular momentum about the CoM in W and rotational energy, from the state alone.
Eigen::Vector3d angularMomentum_W(const BodyState& s, const Eigen::Matrix3d& I_B) {
  return s.q_WB * (I_B * s.w_WB_B);
}
double rotationalEnergy(const BodyState& s, const Eigen::Matrix3d& I_B) {
  return 0.5 * s.w_WB_B.dot(I_B * s.w_WB_B);
}

// Tests of time.

TEST(WorldTime, OneStepIsExactlyOneDt) {
  VehicleConfig c = iris();
  c.drag_linear_Nspm.setZero();
  World world(worldConfig(kG, false));
  Vehicle& v = add(world, c, at(0, 0, 10));
  EXPECT_EQ(world.tick(), 0);
  EXPECT_EQ(world.time_s(), 0.0);
  EXPECT_EQ(world.dt_s(), 1e-3);
  world.step();
  EXPECT_EQ(world.tick(), 1);
  EXPECT_EQ(world.time_s(), 1e-3);
  // One Bullet step of exactly dt: v = -g dt (not 1/60 s, not zero internal steps).
  EXPECT_NEAR(v.state().v_WB_W.z(), -kG * 1e-3, 1e-15);
  run(world, 1233);
  EXPECT_EQ(world.tick(), 1234);
  EXPECT_EQ(world.time_s(), 1234 * 1e-3);  // a product, not a sum of dts
  EXPECT_NEAR(v.state().v_WB_W.z(), -kG * 1.234, 1e-12);
}

TEST(WorldTime, RateSetsDt) {
  WorldConfig wc = worldConfig(kG, false);
  wc.rate_hz = 400;
  World world(wc);
  EXPECT_EQ(world.dt_s(), 1.0 / 400);
  VehicleConfig c = iris();
  c.drag_linear_Nspm.setZero();
  Vehicle& v = add(world, c, at(0, 0, 10));
  run(world, 400);
  EXPECT_EQ(world.tick(), 400);
  EXPECT_EQ(world.time_s(), 1.0);
  EXPECT_NEAR(v.state().v_WB_W.z(), -kG, 1e-12);
}

// Tests of translation.

TEST(WorldHover, HoverSpeedHoldsAltitude) {
  // GIVEN iris at 10 m over the ground with every rotor at Omega = sqrt(m g / (N kf)) and
  // the throttle sigma = Omega / cr that holds it
  const VehicleConfig c = iris();
  World world(worldConfig(kG, true));
  Vehicle& v = add(world, c, at(0, 0, 10));
  const double kf = c.rotors[0].motor.kf_Ns2;
  const double omega_h = std::sqrt(c.mass_kg * kG / (4 * kf));
  EXPECT_NEAR(omega_h, 793.54, 0.01);
  holdRotors(v, omega_h);
  // WHEN 5 s pass
  run(world, 5000);
  // THEN it stays put. Thrust equals weight up to rounding (1e-16 relative) and the
  // moments of iris' quad-x layout cancel, so drift is far below 1 um (measured: 0).
  // A thrust 0.1 % off would move it 12 mm, a reactive-torque sign error would yaw it.
  const BodyState s = v.state();
  EXPECT_NEAR(s.p_WB.z(), 10.0, 1e-6);
  EXPECT_NEAR(s.p_WB.x(), 0.0, 1e-6);
  EXPECT_NEAR(s.p_WB.y(), 0.0, 1e-6);
  EXPECT_LT(s.w_WB_B.norm(), 1e-9);
  EXPECT_LT(s.q_WB.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  for (size_t i = 0; i < v.rotorCount(); ++i)
    EXPECT_NEAR(v.rotor(i).state().omega_radps, omega_h, 1e-9);
}

TEST(WorldHover, OnePercentMoreSpeedClimbsAtTheClosedFormRate) {
  // GIVEN iris at 10 m with rotors at 1.01 Omega_hover: thrust 1.0201 m g, so the net
  // acceleration is a = (1.01^2 - 1) g, less the linear drag D_z v.
  const VehicleConfig c = iris();
  World world(worldConfig(kG, false));
  Vehicle& v = add(world, c, at(0, 0, 10));
  const double omega_h = std::sqrt(c.mass_kg * kG / (4 * c.rotors[0].motor.kf_Ns2));
  holdRotors(v, 1.01 * omega_h);
  const double a = (1.01 * 1.01 - 1) * kG;
  const double k = c.drag_linear_Nspm.z() / c.mass_kg;  // 1/s
  // THEN v(t) = (a/k)(1 - e^{-kt}), z(t) = z0 + (a/k)(t - (1 - e^{-kt})/k).
  // Semi-implicit Euler (v first, then x with the new v) leads z by a t dt / 2 at first
  // order (measured 1.97e-4 m at 2 s against 1.97e-4 predicted); tolerance that bound
  // + 10 %. A thrust linear in Omega (a = 0.01 g) would be 0.2 m off at 2 s.
  for (int n = 1; n <= 2000; ++n) {
    world.step();
    if (n % 500 != 0) continue;
    const double t = n * world.dt_s();
    const double vz = (a / k) * (1 - std::exp(-k * t));
    const double z = 10 + (a / k) * (t - (1 - std::exp(-k * t)) / k);
    const BodyState s = v.state();
    EXPECT_NEAR(s.p_WB.z(), z, 1.1 * a * t * world.dt_s() / 2) << "t = " << t;
    EXPECT_NEAR(s.v_WB_W.z(), vz, 1.1 * a * world.dt_s()) << "t = " << t;  // measured 1.2e-5
  }
}

TEST(WorldFreeFall, FollowsParabolaWithinTheSemiImplicitEulerBound) {
  // GIVEN iris without drag at 100 m, motors off, no ground
  VehicleConfig c = iris();
  c.drag_linear_Nspm.setZero();
  World world(worldConfig(kG, false));
  Vehicle& v = add(world, c, at(0, 0, 100));
  const double dt = world.dt_s();
  // THEN Bullet's semi-implicit Euler gives exactly z_n = z0 - g dt^2 n (n+1) / 2, i.e. the
  // closed form z0 - g t^2/2 less g t dt / 2 (4.9 mm at 1 s; measured equal to 1e-12):
  // |error| <= g t dt / 2. The velocity v_n = -g t_n is exact.
  for (int n = 1; n <= 3000; ++n) {
    world.step();
    if (n != 250 && n != 1000 && n != 2000 && n != 3000) continue;
    const double t = n * dt;
    const BodyState s = v.state();
    const double closed = 100 - kG * t * t / 2;
    EXPECT_LE(std::abs(s.p_WB.z() - closed), kG * t * dt / 2 + 1e-9) << "t = " << t;
    EXPECT_NEAR(s.p_WB.z(), 100 - kG * dt * dt * n * (n + 1) / 2, 1e-9) << "t = " << t;
    EXPECT_NEAR(s.v_WB_W.z(), -kG * t, 1e-9) << "t = " << t;
    EXPECT_NEAR(s.p_WB.x(), 0, 1e-12);
    EXPECT_NEAR(s.p_WB.y(), 0, 1e-12);
  }
}

TEST(WorldDrag, FallReachesTerminalVelocity) {
  // GIVEN iris (D_z = 0.1 N s/m: v_term = m g / D_z = 147.1 m/s, time constant m / D_z =
  // 15 s) falling level from rest, motors off, no ground
  const VehicleConfig c = iris();
  World world(worldConfig(kG, false));
  Vehicle& v = add(world, c, at(0, 0, 0));
  const double D = c.drag_linear_Nspm.z();
  const double v_term = c.mass_kg * kG / D;
  const double k = D / c.mass_kg;
  // WHEN it has fallen one time constant THEN v = -v_term (1 - e^{-kt}). Drag uses the
  // velocity at the start of the step, giving (1 - k dt)^n = e^{-kt} (1 - k^2 t dt / 2 + ..)
  // instead of e^{-kt}: a gap of v_term e^{-kt} k^2 t dt / 2 = 1.80e-3 m/s (measured
  // 1.804e-3). Tolerance: that + 10 %; drag D/2 or 2D would be metres per second off.
  const double t1 = 15.0;
  run(world, 15000);
  const double v15 = -v_term * (1 - std::exp(-k * t1));
  const double gap = v_term * std::exp(-k * t1) * k * k * t1 * world.dt_s() / 2;
  EXPECT_NEAR(v.state().v_WB_W.z(), v15, 1.1 * gap);
  // WHEN 20 time constants have passed THEN it falls at v_term: the discrete fixed point
  // is exactly -m g / D, and e^{-20} v_term = 3e-7 m/s is left (measured 3.0e-7).
  run(world, 285000);
  EXPECT_NEAR(v.state().v_WB_W.z(), -v_term, 1e-6);
  EXPECT_NEAR(v.state().v_WB_W.x(), 0, 1e-12);
  EXPECT_NEAR(v.state().v_WB_W.y(), 0, 1e-12);
}

TEST(WorldDrag, DragActsOnTheVelocityRelativeToTheAir) {
  // GIVEN iris at rest in zero gravity in a steady 5 m/s east wind, motors off
  // THEN drag pushes it downwind: v_x = 5 (1 - e^{-k t}), k = D_x / m, to the O(dt) gap
  // of the explicit drag step (as in FallReachesTerminalVelocity); y and z stay at rest.
  const VehicleConfig c = iris();
  World world(worldConfig(0, false));
  Vehicle& v = add(world, c, at(0, 0, 0));
  const double wind = 5.0;
  v.setAirVelocity({wind, 0, 0});
  const double k = c.drag_linear_Nspm.x() / c.mass_kg;
  run(world, 10000);
  const double t = 10.0;
  const double expected = wind * (1 - std::exp(-k * t));
  const double gap = wind * std::exp(-k * t) * k * k * t * world.dt_s() / 2;
  EXPECT_NEAR(v.state().v_WB_W.x(), expected, 1.1 * gap + 1e-12);
  EXPECT_NEAR(v.state().v_WB_W.y(), 0, 1e-12);
  EXPECT_NEAR(v.state().v_WB_W.z(), 0, 1e-12);
  // A vehicle already moving with the air feels no drag at all.
  World still(worldConfig(0, false));
  BodyState s = at(0, 0, 0);
  s.v_WB_W = {wind, 0, 0};
  Vehicle& w = add(still, c, s);
  w.setAirVelocity({wind, 0, 0});
  run(still, 1000);
  EXPECT_NEAR(w.state().v_WB_W.x(), wind, 1e-12);
}

// Tests of torque-free rotation.

Eigen::Matrix3d asymmetricDiagonal() { return Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal(); }

// Not diagonal: the builder must find its principal axes for Bullet.
Eigen::Matrix3d fullTensor() {
  Eigen::Matrix3d I;
  I << 0.015, 0.002, -0.001,  //
      0.002, 0.022, 0.003,    //
      -0.001, 0.003, 0.028;
  return I;
}

struct Drift {
  double momentum = 0;  // max |L_W(t) - L_W(0)| / |L_W(0)|
  double energy = 0;    // max |E(t) - E(0)| / E(0)
  double energy_gain = 0;  // max (E(t) - E(0)) / E(0)
  double min_w = 1e300, max_w = -1e300;  // range of each body rate (the axis of interest)
  int axis = 0;
};

// Spins a rotorless body in zero gravity for `duration_s` and records the drift.
Drift spinFreely(const Eigen::Matrix3d& I_B, const Eigen::Vector3d& w0_B, int axis,
                 double rate_hz, double duration_s) {
  WorldConfig wc = worldConfig(0, false);
  wc.rate_hz = rate_hz;
  World world(wc);
  BodyState s0 = at(0, 0, 0);
  s0.q_WB = quatFromEuler(0.3, -0.2, 1.0);
  s0.w_WB_B = w0_B;
  Vehicle& v = add(world, bareBody(I_B), s0);
  const Eigen::Vector3d L0 = angularMomentum_W(v.state(), I_B);
  const double E0 = rotationalEnergy(v.state(), I_B);
  Drift d;
  d.axis = axis;
  const int steps = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int n = 0; n < steps; ++n) {
    world.step();
    const BodyState s = v.state();
    const double dE = (rotationalEnergy(s, I_B) - E0) / E0;
    d.momentum = std::max(d.momentum, (angularMomentum_W(s, I_B) - L0).norm() / L0.norm());
    d.energy = std::max(d.energy, std::abs(dE));
    d.energy_gain = std::max(d.energy_gain, dE);
    d.min_w = std::min(d.min_w, s.w_WB_B[axis]);
    d.max_w = std::max(d.max_w, s.w_WB_B[axis]);
  }
  return d;
}

TEST(WorldRotation, SetStateRatesComeBackUnchanged) {
  // Through Bullet's principal frame P and back, for a diagonal and a full tensor.
  for (const Eigen::Matrix3d& I : {asymmetricDiagonal(), fullTensor()}) {
    World world(worldConfig(0, false));
    BodyState s0 = at(1, 2, 3);
    s0.q_WB = quatFromEuler(0.3, -0.2, 1.0);
    s0.w_WB_B = Eigen::Vector3d(1.0, 4.0, -2.0);
    s0.v_WB_W = Eigen::Vector3d(0.5, -0.25, 2.0);
    Vehicle& v = add(world, bareBody(I), s0);
    const BodyState s = v.state();
    EXPECT_LT((s.w_WB_B - s0.w_WB_B).norm(), 1e-12);
    EXPECT_LT(s.q_WB.angularDistance(s0.q_WB), 1e-12);
    EXPECT_LT((s.p_WB - s0.p_WB).norm(), 1e-12);
    EXPECT_LT((s.v_WB_W - s0.v_WB_W).norm(), 1e-12);
  }
}

TEST(WorldRotation, FirstStepFollowsEulersEquations) {
  // GIVEN a free body spinning at w = (0.3, 0.2, 5) rad/s, no torque
  // THEN dw_B/dt = -I^-1 (w x I w) (Euler's equations, body frame). Bullet's implicit
  // step lags this at first order: measured relative error 5.0e-3 (diagonal) and 3.0e-3
  // (full tensor) ~ |w| dt; bound 2 |w| dt. Without the gyroscopic term the body rates
  // would not change at all (error 100 %); a wrong principal frame gives O(1) errors.
  for (const Eigen::Matrix3d& I : {asymmetricDiagonal(), fullTensor()}) {
    const Eigen::Vector3d w0(0.3, 0.2, 5.0);
    World world(worldConfig(0, false));
    BodyState s0 = at(0, 0, 0);
    s0.q_WB = quatFromEuler(0.3, -0.2, 1.0);
    s0.w_WB_B = w0;
    Vehicle& v = add(world, bareBody(I), s0);
    world.step();
    const Eigen::Vector3d got = (v.state().w_WB_B - w0) / world.dt_s();
    const Eigen::Vector3d want = -I.inverse() * w0.cross(I * w0);
    EXPECT_LT((got - want).norm(), 2 * w0.norm() * world.dt_s() * want.norm())
        << "got " << got.transpose() << ", want " << want.transpose();
  }
}

TEST(WorldRotation, TorqueFreeSpinConservesMomentumAndEnergy) {
  // GIVEN free bodies spun at about 5 rad/s for 10 s at 1 kHz
  // THEN L_W = R_WB I_B w_B and E = w.I w / 2 stay constant up to Bullet's implicit
  // gyroscopic integration error, which is first order in dt (next test) and dissipative:
  // energy never rises. Bounds are about twice the measured drift:
  //   case           |dL|/|L| measured   |dE|/E measured
  //   major axis     1.41e-3             5.7e-4
  //   minor axis     1.56e-3             9.9e-4
  //   intermediate   7.28e-3             1.43e-2  (two flips; most loss is in the flips)
  //   full tensor    1.72e-3             3.41e-3
  // With the gyroscopic term off, or a body frame off by the principal rotation, L_W
  // would swing by O(1) as the body turns.
  struct Case {
    const char* name;
    Eigen::Matrix3d I;
    Eigen::Vector3d w0;
    double max_dL, max_dE;
  };
  const std::vector<Case> cases = {
      {"major axis", asymmetricDiagonal(), {0.3, 0.2, 5.0}, 3e-3, 1.5e-3},
      {"minor axis", asymmetricDiagonal(), {5.0, 0.3, 0.2}, 3e-3, 2e-3},
      {"intermediate axis", asymmetricDiagonal(), {0.05, 5.0, 0.05}, 1.5e-2, 3e-2},
      {"full tensor", fullTensor(), {1.0, 4.0, -2.0}, 3.5e-3, 7e-3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Drift d = spinFreely(c.I, c.w0, 0, 1000, 10.0);
    EXPECT_LT(d.momentum, c.max_dL);
    EXPECT_LT(d.energy, c.max_dE);
    EXPECT_LE(d.energy_gain, 1e-12);
  }
}

TEST(WorldRotation, DriftIsFirstOrderInDt) {
  // The drift above is integration error, not a modelling error: it halves when dt
  // halves (measured ratios 1.994 for L and 1.991 for E, intermediate axis, 10 s).
  const Eigen::Vector3d w0(0.05, 5.0, 0.05);
  const Drift d1 = spinFreely(asymmetricDiagonal(), w0, 1, 1000, 10.0);
  const Drift d2 = spinFreely(asymmetricDiagonal(), w0, 1, 2000, 10.0);
  EXPECT_NEAR(d1.momentum / d2.momentum, 2.0, 0.2);
  EXPECT_NEAR(d1.energy / d2.energy, 2.0, 0.2);
}

TEST(WorldRotation, MajorAxisSpinIsStableIntermediateAxisFlips) {
  // GIVEN the same body spun mostly about z (largest I) or about y (intermediate I)
  // THEN (Euler's stability theorem) the major-axis spin keeps its rate within the small
  // nutation (w_z stays near 5 rad/s), while the intermediate-axis spin tumbles: w_y
  // reverses sign (Dzhanibekov effect, first flip between t = 2 s and 4 s). Both need the
  // gyroscopic term: without it the body rates stay constant.
  const Drift major = spinFreely(asymmetricDiagonal(), {0.3, 0.2, 5.0}, 2, 1000, 10.0);
  EXPECT_GT(major.min_w, 4.9);
  EXPECT_LT(major.max_w, 5.1);
  const Drift inter = spinFreely(asymmetricDiagonal(), {0.05, 5.0, 0.05}, 1, 1000, 10.0);
  EXPECT_LT(inter.min_w, -4.5);
  EXPECT_GT(inter.max_w, 4.9);
}

// Tests of rotor torques.

TEST(WorldRotorTorque, ReactiveTorqueYawsTheBodyAgainstTheRotors) {
  // GIVEN the '+' quad in zero gravity with only one spin sense running at 600 rad/s
  // THEN the body turns opposite to those rotors: ccw rotors -> r < 0, cw -> r > 0,
  // at dr/dt = N km W^2 / Izz (= 14.4 rad/s^2 here). The yaw axis is principal and the
  // thrust moments of a pair cancel, so r grows exactly linearly (rounding only).
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    SCOPED_TRACE(spin == Spin::kCcw ? "ccw" : "cw");
    const VehicleConfig c = plusQuad();
    World world(worldConfig(0, false));
    Vehicle& v = add(world, c, at(0, 0, 0));
    const double omega = 600;
    std::vector<double> speeds(4, 0.0), sigma(4, 0.0);
    for (size_t i = 0; i < 4; ++i) {
      if (c.rotors[i].spin != spin) continue;
      speeds[i] = omega;
      sigma[i] = omega / c.rotors[i].motor.cr_radps;
    }
    v.setRotorSpeeds(speeds);
    v.setMotorCommands(sigma);
    const double r_dot = 2 * c.rotors[0].motor.km_Nms2 * omega * omega / c.inertia_kgm2(2, 2);
    const double sign = spin == Spin::kCcw ? -1.0 : 1.0;
    world.step();
    EXPECT_NEAR(v.state().w_WB_B.z(), sign * r_dot * world.dt_s(), 1e-12);
    run(world, 99);
    const BodyState s = v.state();
    EXPECT_NEAR(s.w_WB_B.z(), sign * r_dot * 0.1, 1e-9);
    EXPECT_NEAR(s.w_WB_B.x(), 0, 1e-12);
    EXPECT_NEAR(s.w_WB_B.y(), 0, 1e-12);
    // Yaw angle: the discrete sum dt^2 r_dot n (n+1) / 2 at n = 100.
    EXPECT_NEAR(eulerFromQuat(s.q_WB).z(), sign * r_dot * 1e-6 * 100 * 101 / 2, 1e-9);
  }
}

TEST(WorldRotorTorque, IrisCcwRotorsYawItClockwise) {
  // The same sign on the shipped airframe: channels 0 and 1 are ccw in iris.yaml. Their
  // thrust also rolls iris a little (hubs at y = -0.22 and +0.20), which does not couple
  // into r in the first step.
  const VehicleConfig c = iris();
  World world(worldConfig(0, false));
  Vehicle& v = add(world, c, at(0, 0, 0));
  const double omega = 700;
  const std::vector<double> speeds = {omega, omega, 0, 0};
  const std::vector<double> sigma = {omega / 1100, omega / 1100, 0, 0};
  v.setRotorSpeeds(speeds);
  v.setMotorCommands(sigma);
  world.step();
  const double r_dot = 2 * c.rotors[0].motor.km_Nms2 * omega * omega / c.inertia_kgm2(2, 2);
  EXPECT_NEAR(v.state().w_WB_B.z(), -r_dot * world.dt_s(), 1e-6 * r_dot * world.dt_s());
}

// A rotorless body plus one rotor at its CoM that makes no thrust and no drag torque:
// only its gyroscopic moment acts.
VehicleConfig bodyWithFlywheel(const Eigen::Matrix3d& I_B, Spin spin, double J_r) {
  VehicleConfig c = bareBody(I_B);
  RotorConfig r;
  r.spin = spin;
  r.motor.rotor_inertia_kgm2 = J_r;
  r.motor.omega_max_radps = 1000;
  r.motor.cr_radps = 1000;
  c.rotors.push_back(r);
  return c;
}

TEST(WorldRotorTorque, GyroscopicMomentPitchesARollingBody) {
  // GIVEN a body with a rotor (J_r = 1e-4, W = 500 rad/s) rolling at p = 1 rad/s, zero g
  // THEN tau = -J_r (w x s W z) = +s J_r W p y: pitch acceleration s J_r W p / Iyy
  // (2 rad/s^2). Ixx != Iyy makes a wrong divisor show; w along a principal axis keeps
  // Bullet's own gyroscopic term at zero for this first step.
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    SCOPED_TRACE(spin == Spin::kCcw ? "ccw" : "cw");
    const VehicleConfig c =
        bodyWithFlywheel(Eigen::Vector3d(0.015, 0.025, 0.03).asDiagonal(), spin, 1e-4);
    World world(worldConfig(0, false));
    BodyState s0 = at(0, 0, 0);
    s0.w_WB_B = Eigen::Vector3d(1.0, 0, 0);
    Vehicle& v = add(world, c, s0);
    holdRotors(v, 500);
    world.step();
    const double q_dot = spinSign(spin) * 1e-4 * 500 * 1.0 / 0.025;
    const BodyState s1 = v.state();
    EXPECT_NEAR(s1.w_WB_B.y(), q_dot * world.dt_s(), 1e-12);
    EXPECT_NEAR(s1.w_WB_B.x(), 1.0, 1e-12);
    EXPECT_NEAR(s1.w_WB_B.z(), 0, 1e-12);
  }
}

TEST(WorldRotorTorque, GyroscopicMomentTurnsTheRatesAtJrOmegaOverI) {
  // GIVEN an axisymmetric body (Ixx = Iyy = I) with a ccw rotor (h = J_r W = 0.05 N m s)
  // rolling at p0 = 1 rad/s in zero gravity
  // THEN Euler's equations reduce to dp/dt = -(h/I) q, dq/dt = (h/I) p: the body rates
  // turn counter-clockwise in the (p, q) plane at lambda = h / I = 2.5 rad/s, r = 0.
  // The rotor moment is explicit in the step, so the amplitude grows by
  // sqrt(1 + (lambda dt)^2) a step: 1.56e-3 after 0.5 s (measured 1.56e-3); bound 2e-3.
  const VehicleConfig c =
      bodyWithFlywheel(Eigen::Vector3d(0.02, 0.02, 0.035).asDiagonal(), Spin::kCcw, 1e-4);
  World world(worldConfig(0, false));
  BodyState s0 = at(0, 0, 0);
  s0.w_WB_B = Eigen::Vector3d(1.0, 0, 0);
  Vehicle& v = add(world, c, s0);
  holdRotors(v, 500);
  const double lambda = 1e-4 * 500 / 0.02;
  double max_err = 0;
  for (int n = 1; n <= 500; ++n) {
    world.step();
    const double t = n * world.dt_s();
    const Eigen::Vector3d want(std::cos(lambda * t), std::sin(lambda * t), 0);
    max_err = std::max(max_err, (v.state().w_WB_B - want).norm());
  }
  EXPECT_LT(max_err, 2e-3);
}

// Tests of contacts.

double tiltRad(const BodyState& s) {
  return std::acos(std::clamp((s.q_WB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

TEST(WorldContact, RestsOnTheGroundWithoutSinkingOrCreeping) {
  // GIVEN iris placed at its rest height (CoM bottom_m above z = 0), motors off
  // WHEN 10 s pass THEN it stays within 1 mm in x, y and z and stays level.
  // Measured: max |dz| 8.3e-6 m (first contact), |dxy| 6.9e-7 m, tilt 2.5e-5 rad.
  const VehicleConfig c = iris();
  const double h = c.collision.bottom_m();
  EXPECT_DOUBLE_EQ(h, 0.055);
  World world(worldConfig(kG, true));
  Vehicle& v = add(world, c, at(1, 2, h));
  double max_dz = 0, max_dxy = 0, max_tilt = 0;
  for (int n = 0; n < 10000; ++n) {
    world.step();
    const BodyState s = v.state();
    max_dz = std::max(max_dz, std::abs(s.p_WB.z() - h));
    max_dxy = std::max(max_dxy, (s.p_WB.head<2>() - Eigen::Vector2d(1, 2)).norm());
    max_tilt = std::max(max_tilt, tiltRad(s));
  }
  EXPECT_LT(max_dz, 1e-3);
  EXPECT_LT(max_dxy, 1e-3);
  EXPECT_LT(max_tilt, 1e-3);
  EXPECT_NEAR(v.state().p_WB.z(), h, 1e-4);  // no slow sinking: measured 1e-11 at 10 s
  EXPECT_LT(v.state().v_WB_W.norm(), 1e-6);
}

TEST(WorldContact, DroppedVehicleSettlesAtRestHeight) {
  // GIVEN iris released 0.3 m above its rest height (restitution 0)
  // THEN it lands and comes to rest at bottom_m within 1 mm (measured: 1e-11 m after
  // 0.5 s). Bullet lets a contact penetrate briefly at impact (2.4 m/s): measured 0.96 mm
  // deepest; bound 5 mm, far from falling through (55 mm).
  const VehicleConfig c = iris();
  const double h = c.collision.bottom_m();
  World world(worldConfig(kG, true));
  Vehicle& v = add(world, c, at(0, 0, h + 0.3));
  double min_z = 1e300;
  for (int n = 0; n < 2000; ++n) {
    world.step();
    min_z = std::min(min_z, v.state().p_WB.z());
  }
  EXPECT_GT(min_z, h - 5e-3);
  EXPECT_NEAR(v.state().p_WB.z(), h, 1e-3);
  EXPECT_LT(v.state().v_WB_W.norm(), 1e-3);
  EXPECT_LT(tiltRad(v.state()), 1e-3);
}

TEST(WorldContact, WithoutGroundTheVehicleFallsThroughZEqualsZero) {
  // GIVEN iris at its rest height but ground: false
  // THEN nothing holds it: after 1 s it is about g/2 = 4.9 m below where it started
  // (4.8 m and -9.49 m/s with iris' drag).
  const VehicleConfig c = iris();
  const double h = c.collision.bottom_m();
  World world(worldConfig(kG, false));
  Vehicle& v = add(world, c, at(0, 0, h));
  run(world, 1000);
  EXPECT_LT(v.state().p_WB.z(), h - 4.7);
  EXPECT_LT(v.state().v_WB_W.z(), -9.4);
}

TEST(WorldContact, VehicleDroppedOnAnotherStopsOnTop) {
  // GIVEN iris A resting on the ground and iris B released 0.4 m above A's top face
  // THEN B comes to rest on A (CoM at 3 bottom_m = 0.165 m, measured within 5e-7 m), and
  // A is not pushed into the ground.
  const VehicleConfig c = iris();
  const double h = c.collision.bottom_m();
  World world(worldConfig(kG, true));
  Vehicle& a = add(world, c, at(0, 0, h));
  Vehicle& b = add(world, c, at(0.05, 0.03, 3 * h + 0.4));
  double min_gap = 1e300;  // B's CoM above A's, less the two half heights
  for (int n = 0; n < 2000; ++n) {
    world.step();
    min_gap = std::min(min_gap, b.state().p_WB.z() - a.state().p_WB.z() - 2 * h);
  }
  // Transient overlap at the 2.8 m/s impact: measured 2.7 mm of the 110 mm height.
  EXPECT_GT(min_gap, -5e-3);
  EXPECT_NEAR(b.state().p_WB.z(), 3 * h, 1e-3);
  EXPECT_NEAR(a.state().p_WB.z(), h, 1e-3);
  EXPECT_LT(b.state().v_WB_W.norm(), 1e-3);
}

TEST(WorldContact, BoxObstacleStopsAFallingVehicleAtItsTopFace) {
  // GIVEN a 2 x 2 x 1 m box (yawed 0.4 rad) whose top face is at z = 1 m, and iris released
  // above its centre at 2 m
  // THEN iris rests on the top face: CoM at 1 + bottom_m (measured within 3e-10 m).
  const VehicleConfig c = iris();
  const double h = c.collision.bottom_m();
  WorldConfig wc = worldConfig(kG, true);
  BoxObstacle box;
  box.size_m = Eigen::Vector3d(2, 2, 1);
  box.p_WO = Eigen::Vector3d(3, 0, 0.5);
  box.yaw_rad = 0.4;
  wc.obstacles.push_back(box);
  World world(wc);
  Vehicle& v = add(world, c, at(3, 0, 2));
  run(world, 2000);
  EXPECT_NEAR(v.state().p_WB.z(), 1 + h, 1e-3);
  EXPECT_NEAR(v.state().p_WB.x(), 3, 1e-3);
  EXPECT_LT(v.state().v_WB_W.norm(), 1e-3);
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

TEST(WorldContact, InContactReportsGroundTouchAndFlight) {
  // GIVEN iris resting on the ground and a second one at 5 m, THEN only the first is in
  // contact; WHEN the second has fallen for 1.2 s it touches down too.
  const VehicleConfig c = iris();
  World world(worldConfig(kG, true));
  add(world, c, at(0, 0, c.collision.bottom_m()));
  add(world, c, at(3, 0, 5));
  run(world, 10);
  EXPECT_TRUE(world.inContact(0));
  EXPECT_FALSE(world.inContact(1));
  run(world, 1200);
  EXPECT_TRUE(world.inContact(1));
}

}  // namespace
}  // namespace quadsim
