#include "engine/control/mixer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_vehicles.h"

namespace quadsim {
namespace {

VehicleConfig load(const std::string& name) { return test::shippedVehicle(name); }

// Thrust along z and torque that rotor thrusts f produce (the allocation written out from
// the geometry, independent of the mixer's matrix).
Eigen::Vector4d wrenchOf(const VehicleConfig& v, const Eigen::VectorXd& f) {
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const RotorConfig& r = v.rotors[i];
    const double fi = f[static_cast<Eigen::Index>(i)];
    const bool quad = r.motor.thrust_model == ThrustModel::kQuadratic;
    const double kappa = quad ? r.motor.km_Nms2 / r.motor.kf_Ns2 : r.motor.c_Nm / r.motor.a_N;
    w[0] += fi * r.axis_B.z();
    const Eigen::Vector3d tau = r.p_BR_B.cross(fi * r.axis_B) - spinSign(r.spin) * kappa * fi * r.axis_B;
    w.tail<3>() += tau;
  }
  return w;
}

TEST(Mixer, UnsaturatedDemandIsReproducedExactly) {
  for (const char* name : {"iris", "fg_quad", "dipo_quad", "crazyflie"}) {
    const VehicleConfig v = load(name);
    const Mixer mixer(v);
    const double weight = v.mass_kg * 9.80665;
    const Eigen::Vector3d tau(0.01 * weight * 0.1, -0.02 * weight * 0.1, 0.002 * weight * 0.01);
    const Eigen::VectorXd f = mixer.allocate(weight, tau);
    const Eigen::Vector4d w = wrenchOf(v, f);
    EXPECT_NEAR(w[0], weight, 1e-9) << name;
    EXPECT_NEAR(w[1], tau.x(), 1e-9) << name;
    EXPECT_NEAR(w[2], tau.y(), 1e-9) << name;
    EXPECT_NEAR(w[3], tau.z(), 1e-9) << name;
  }
}

TEST(Mixer, HoverThrottleMatchesClosedForm) {
  // GIVEN iris, WHEN asked for its weight with no torque, THEN every rotor gets
  // sigma = sqrt(m g / (4 kf)) / cr = 793.54 / 1100.
  const VehicleConfig v = load("iris");
  const std::vector<double> sigma = Mixer(v).mix(v.mass_kg * 9.80665, Eigen::Vector3d::Zero());
  const double expected = std::sqrt(v.mass_kg * 9.80665 / (4 * 5.84e-6)) / 1100;
  for (double s : sigma) EXPECT_NEAR(s, expected, 1e-9);
  // dipo_quad's linear model: duty = (f - b) / a = 0.5 at hover.
  const VehicleConfig d = load("dipo_quad");
  for (double s : Mixer(d).mix(d.mass_kg * 9.80665, Eigen::Vector3d::Zero())) EXPECT_NEAR(s, 0.5, 1e-3);
}

TEST(Mixer, RollPitchWinOverThrustAtFullThrottle) {
  // GIVEN a demand for more than full thrust plus a roll torque,
  // THEN the roll torque is delivered in full and the collective gives way.
  const VehicleConfig v = load("iris");
  const Mixer mixer(v);
  const double roll = 0.5;
  const Eigen::VectorXd f = mixer.allocate(2 * mixer.maxCollectiveThrust_N(), {roll, 0, 0});
  const Eigen::Vector4d w = wrenchOf(v, f);
  EXPECT_NEAR(w[1], roll, 1e-6);
  EXPECT_LT(w[0], mixer.maxCollectiveThrust_N());
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    EXPECT_GE(f[i], 0);
    EXPECT_LE(f[i], mixer.maxThrust_N()[i] + 1e-12);
  }
}

TEST(Mixer, RollPitchWinOverThrustAtZeroThrottle) {
  const VehicleConfig v = load("iris");
  const Mixer mixer(v);
  const Eigen::VectorXd f = mixer.allocate(0, {0, 0.3, 0});
  EXPECT_NEAR(wrenchOf(v, f)[2], 0.3, 1e-6);
  EXPECT_GT(wrenchOf(v, f)[0], 0);  // collective raised to make room
}

TEST(Mixer, YawGivesWayFirst) {
  // Near full thrust with a large yaw demand, roll and thrust hold and yaw is cut.
  const VehicleConfig v = load("iris");
  const Mixer mixer(v);
  const double thrust = 0.9 * mixer.maxCollectiveThrust_N();
  const Eigen::VectorXd f = mixer.allocate(thrust, {0.2, 0, 5.0});
  const Eigen::Vector4d w = wrenchOf(v, f);
  EXPECT_NEAR(w[0], thrust, 1e-6);
  EXPECT_NEAR(w[1], 0.2, 1e-6);
  EXPECT_GT(w[3], 0);
  EXPECT_LT(w[3], 5.0);
}

TEST(Mixer, ImpossibleRollIsScaledNotFlipped) {
  const VehicleConfig v = load("iris");
  const Mixer mixer(v);
  const Eigen::VectorXd f = mixer.allocate(v.mass_kg * 9.80665, {100, 0, 0});
  const Eigen::Vector4d w = wrenchOf(v, f);
  EXPECT_GT(w[1], 0);  // the largest roll torque the rotors can make, same sign
  EXPECT_NEAR(w[2], 0, 1e-6);
}

TEST(Mixer, CoaxialOrPlanarDegenerateGeometryIsRejected) {
  VehicleConfig v = load("iris");
  for (auto& r : v.rotors) r.p_BR_B = Eigen::Vector3d::Zero();  // no lever arms
  EXPECT_THROW(Mixer{v}, std::invalid_argument);
}

}  // namespace
}  // namespace quadsim
