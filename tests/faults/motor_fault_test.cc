// Motor fault models (faults/motor_fault.h): each kind against its formula, the ramp, and
// composition of several faults on one rotor.
#include "faults/motor_fault.h"

#include <gtest/gtest.h>

#include <cmath>

#include "faults/fault_set.h"
#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using test::faultFrom;
using test::quadVehicle;

constexpr double kDt = 0.001;

MotorFaultParams params(const std::string& map, double current = 0) {
  const VehicleConfig v = quadVehicle();
  return resolveMotorFault(faultFrom(map, v), v.rotors[0].motor, kDt, current);
}

RotorFaultEffect one(const std::string& map, double f, double sigma_in, int64_t ticks = 0,
                     double current = 0) {
  return motorFaultEffect(params(map, current), f, ticks, sigma_in, 0.0);
}

TEST(MotorFault, RampFraction) {
  EXPECT_EQ(rampFraction(0, 0), 1.0);
  EXPECT_EQ(rampFraction(0, 2000), 0.0);
  EXPECT_EQ(rampFraction(1000, 2000), 0.5);
  EXPECT_EQ(rampFraction(2000, 2000), 1.0);
  EXPECT_EQ(rampFraction(5000, 2000), 1.0);
}

TEST(MotorFault, LossScalesThrustAndTorque) {
  const RotorFaultEffect e = one("{motor: 0, kind: loss, effectiveness: 0.6}", 1, 0.5);
  EXPECT_EQ(e.thrust_scale, 0.6);
  EXPECT_EQ(e.torque_scale, 0.6);
  EXPECT_EQ(e.sigma, 0.5);
  // Halfway through the ramp effectiveness is 1 + 0.5 (0.6 - 1) = 0.8.
  const RotorFaultEffect half = one("{motor: 0, kind: loss, effectiveness: 0.6}", 0.5, 0.5);
  EXPECT_DOUBLE_EQ(half.thrust_scale, 0.8);
  EXPECT_DOUBLE_EQ(half.torque_scale, 0.8);
}

TEST(MotorFault, OffCutsTheThrottle) {
  EXPECT_EQ(one("{motor: 0, kind: off}", 1, 0.7).sigma, 0.0);
  EXPECT_DOUBLE_EQ(one("{motor: 0, kind: off}", 0.25, 0.8).sigma, 0.6);
}

TEST(MotorFault, StuckAtGivenOrCurrentCommand) {
  EXPECT_EQ(one("{motor: 0, kind: stuck, command: 0.3}", 1, 0.9).sigma, 0.3);
  EXPECT_EQ(one("{motor: 0, kind: stuck}", 1, 0.9, 0, 0.45).sigma, 0.45);
  EXPECT_DOUBLE_EQ(one("{motor: 0, kind: stuck, command: 0.2}", 0.5, 0.6).sigma, 0.4);
}

TEST(MotorFault, LimitLagPropDamageReversed) {
  EXPECT_EQ(one("{motor: 0, kind: limit, omega_max_radps: 800}", 1, 0.5).omega_max_radps, 800);
  EXPECT_EQ(one("{motor: 0, kind: limit, omega_max_radps: 800}", 0.5, 0.5).omega_max_radps, 950);
  EXPECT_EQ(one("{motor: 0, kind: lag, tau_scale: 3}", 1, 0.5).tau_scale, 3);
  EXPECT_EQ(one("{motor: 0, kind: lag, tau_scale: 3}", 0.5, 0.5).tau_scale, 2);
  const RotorFaultEffect p = one("{motor: 0, kind: prop_damage, thrust_scale: 0.8, imbalance_N: 0.5}", 1, 0.5);
  EXPECT_EQ(p.thrust_scale, 0.8);
  EXPECT_EQ(p.torque_scale, 1.0);
  EXPECT_EQ(p.imbalance_N, 0.5);
  const RotorFaultEffect ph = one("{motor: 0, kind: prop_damage, thrust_scale: 0.8, imbalance_N: 0.5}", 0.5, 0.5);
  EXPECT_DOUBLE_EQ(ph.thrust_scale, 0.9);
  EXPECT_EQ(ph.imbalance_N, 0.25);
  const RotorFaultEffect r = one("{motor: 0, kind: reversed}", 1, 0.5);
  EXPECT_TRUE(r.reversed);
  EXPECT_EQ(r.sigma, 0.5);
  EXPECT_EQ(r.thrust_scale, 1.0);
}

TEST(MotorFault, IntermittentPatternByTick) {
  // GIVEN period 1 s, duty 0.3 at 1 kHz: powered for ticks 0..299 of each 1000, off after.
  const MotorFaultParams p = params("{motor: 0, kind: intermittent, period_s: 1, duty: 0.3}");
  EXPECT_EQ(p.period_ticks, 1000);
  EXPECT_EQ(p.on_ticks, 300);
  for (int64_t t : {0, 1, 299, 1000, 1299, 5000})
    EXPECT_EQ(motorFaultEffect(p, 1, t, 0.6, 0).sigma, 0.6) << t;
  for (int64_t t : {300, 500, 999, 1300, 1999})
    EXPECT_EQ(motorFaultEffect(p, 1, t, 0.6, 0).sigma, 0.0) << t;
}

TEST(MotorFault, NoiseAddsScaledNormal) {
  const MotorFaultParams p = params("{motor: 0, kind: noise, sigma: 0.05}");
  EXPECT_DOUBLE_EQ(motorFaultEffect(p, 1, 0, 0.5, 2.0).sigma, 0.6);
  EXPECT_DOUBLE_EQ(motorFaultEffect(p, 0.5, 0, 0.5, 2.0).sigma, 0.55);
}

TEST(MotorFault, CompositionRules) {
  RotorFaultEffect total;
  total.sigma = 0.5;
  composeMotorEffect(&total, one("{motor: 0, kind: loss, effectiveness: 0.6}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: loss, effectiveness: 0.5}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: limit, omega_max_radps: 900}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: limit, omega_max_radps: 700}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: lag, tau_scale: 2}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: prop_damage, thrust_scale: 0.5, imbalance_N: 0.2}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: prop_damage, thrust_scale: 1, imbalance_N: 0.3}", 1, total.sigma));
  composeMotorEffect(&total, one("{motor: 0, kind: stuck, command: 1}", 1, total.sigma));
  EXPECT_DOUBLE_EQ(total.thrust_scale, 0.6 * 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(total.torque_scale, 0.3);
  EXPECT_EQ(total.omega_max_radps, 700);
  EXPECT_EQ(total.tau_scale, 2);
  EXPECT_DOUBLE_EQ(total.imbalance_N, 0.5);
  EXPECT_EQ(total.sigma, 1.0);
  // A noise kick past 1 is clamped once composition is finished.
  composeMotorEffect(&total, motorFaultEffect(params("{motor: 0, kind: noise, sigma: 0.1}"), 1, 0, total.sigma, 3));
  finishMotorEffect(&total);
  EXPECT_EQ(total.sigma, 1.0);
}

TEST(MotorFaultSet, HealthyRotorPassesTheCommand) {
  FaultSet set(quadVehicle(), 7, kDt);
  const RotorFaultEffect e = set.motorEffect(1, 0, 0.42);
  EXPECT_EQ(e.sigma, 0.42);
  EXPECT_EQ(e.thrust_scale, 1);
  EXPECT_EQ(e.torque_scale, 1);
  EXPECT_TRUE(std::isinf(e.omega_max_radps));
  EXPECT_EQ(e.tau_scale, 1);
  EXPECT_FALSE(e.reversed);
  EXPECT_EQ(e.imbalance_N, 0);
}

TEST(MotorFaultSet, StuckAtActivationCommandRegardlessOfLaterCommands) {
  FaultSet set(quadVehicle(), 7, kDt);
  for (int64_t t = 0; t < 100; ++t) set.motorEffect(2, t, 0.01 * static_cast<double>(t) / 2);
  set.motorEffect(2, 100, 0.4);
  set.activate(faultFrom("{motor: 2, kind: stuck}"), 101);
  for (int64_t t = 101; t < 200; ++t) EXPECT_EQ(set.motorEffect(2, t, t % 2 ? 0.9 : 0.1).sigma, 0.4) << t;
  EXPECT_EQ(set.motorEffect(1, 150, 0.9).sigma, 0.9);  // another channel is untouched
}

TEST(MotorFaultSet, TwoLossesMultiplyAndRampsCompose) {
  FaultSet set(quadVehicle(), 7, kDt);
  set.activate(faultFrom("{motor: 0, kind: loss, effectiveness: 0.6}"), 0);
  set.activate(faultFrom("{motor: 0, kind: loss, effectiveness: 0.5, ramp_s: 2}"), 1000);
  EXPECT_EQ(set.motorEffect(0, 999, 0.5).thrust_scale, 0.6);
  EXPECT_DOUBLE_EQ(set.motorEffect(0, 2000, 0.5).thrust_scale, 0.6 * 0.75);
  EXPECT_DOUBLE_EQ(set.motorEffect(0, 3000, 0.5).thrust_scale, 0.3);
  EXPECT_DOUBLE_EQ(set.motorEffect(0, 3000, 0.5).torque_scale, 0.3);
  EXPECT_EQ(set.motorEffect(1, 3000, 0.5).thrust_scale, 1.0);
}

TEST(MotorFaultSet, NoiseHasItsSigmaAndIsReproducibleBySeed) {
  const FaultSpec spec = faultFrom("{motor: 3, kind: noise, sigma: 0.05}");
  const auto run = [&](uint64_t seed) {
    FaultSet set(quadVehicle(), seed, kDt);
    set.activate(spec, 0);
    std::vector<double> out;
    for (int64_t t = 0; t < 40000; ++t) out.push_back(set.motorEffect(3, t, 0.5).sigma);
    return out;
  };
  const std::vector<double> a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0, var = 0;
  for (double x : a) mean += x;
  mean /= static_cast<double>(a.size());
  for (double x : a) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(a.size() - 1));
  EXPECT_NEAR(mean, 0.5, 0.001);        // 4 sigma of the mean: 4 * 0.05 / 200
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.02);   // ~5.6 sigma of the sample sd (0.35 %)
}

}  // namespace
}  // namespace quadsim
