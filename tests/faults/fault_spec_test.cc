// parseFault (faults/fault_spec.h): every kind parses to its fields, and each validation
// rule fails with the exact `file:line: key: problem` message.
#include "faults/fault_spec.h"

#include <gtest/gtest.h>

#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using test::faultFrom;
using test::inputError;

const char* kAt = "scenarios/x.yaml:2: timeline[0].fault";

std::string err(const std::string& map) {
  return inputError([&] { faultFrom(map); });
}
std::string at(const std::string& key, const std::string& problem) {
  return std::string(kAt) + key + ": " + problem;
}

TEST(FaultSpecParse, MotorLossWithSchedule) {
  const FaultSpec s = faultFrom("{motor: 2, kind: loss, effectiveness: 0.6, duration_s: 5, ramp_s: 2, id: m2}");
  EXPECT_EQ(s.target, FaultTarget::kMotor);
  EXPECT_EQ(s.channel, 2);
  EXPECT_EQ(s.motor_kind, MotorFaultKind::kLoss);
  EXPECT_EQ(s.effectiveness, 0.6);
  EXPECT_EQ(s.duration_s, 5);
  EXPECT_EQ(s.ramp_s, 2);
  EXPECT_EQ(s.id, "m2");
  EXPECT_EQ(s.key, "timeline[0].fault");
  EXPECT_EQ(s.line, 2);
  EXPECT_EQ(s.describe(), "motor 2 loss effectiveness 0.6");
}

TEST(FaultSpecParse, EveryMotorKind) {
  EXPECT_EQ(faultFrom("{motor: 0, kind: off}").describe(), "motor 0 off");
  const FaultSpec stuck = faultFrom("{motor: 1, kind: stuck}");
  EXPECT_FALSE(stuck.has_command);
  EXPECT_EQ(stuck.describe(), "motor 1 stuck at current command");
  const FaultSpec stuck_at = faultFrom("{motor: 1, kind: stuck, command: 0.3}");
  EXPECT_TRUE(stuck_at.has_command);
  EXPECT_EQ(stuck_at.command, 0.3);
  EXPECT_EQ(faultFrom("{motor: 3, kind: limit, omega_max_radps: 800}").omega_max_radps, 800);
  EXPECT_EQ(faultFrom("{motor: 3, kind: lag, tau_scale: 3}").tau_scale, 3);
  EXPECT_EQ(faultFrom("{motor: 3, kind: noise, sigma: 0.05}").sigma, 0.05);
  const FaultSpec inter = faultFrom("{motor: 0, kind: intermittent, period_s: 1, duty: 0.3}");
  EXPECT_EQ(inter.period_s, 1);
  EXPECT_EQ(inter.duty, 0.3);
  const FaultSpec prop = faultFrom("{motor: 0, kind: prop_damage, thrust_scale: 0.8, imbalance_N: 0.5}");
  EXPECT_EQ(prop.describe(), "motor 0 prop_damage thrust_scale 0.8 imbalance_N 0.5");
  EXPECT_EQ(faultFrom("{motor: 0, kind: reversed}").motor_kind, MotorFaultKind::kReversed);
}

TEST(FaultSpecParse, SensorTargetsAndAxes) {
  const FaultSpec gx = faultFrom("{sensor: imu.gyro.x, kind: bias, value: 0.02}");
  EXPECT_EQ(gx.signal, SensorSignal::kGyro);
  EXPECT_EQ(gx.axes, kAxisX);
  EXPECT_EQ(gx.value, 0.02);
  EXPECT_EQ(gx.describe(), "sensor imu.gyro.x bias value 0.02");
  EXPECT_EQ(faultFrom("{sensor: imu.gyro, kind: drift, rate: 0.1}").axes, kAllAxes);
  EXPECT_EQ(faultFrom("{sensor: imu.accel.z, kind: scale, factor: 2}").axes, kAxisZ);
  EXPECT_EQ(faultFrom("{sensor: mag.y, kind: stuck}").axes, kAxisY);
  EXPECT_EQ(faultFrom("{sensor: baro, kind: bias, value: 3}").signal, SensorSignal::kBaro);
  EXPECT_EQ(faultFrom("{sensor: imu, kind: dropout}").signal, SensorSignal::kImu);
  const FaultSpec noise = faultFrom("{sensor: imu.gyro, kind: noise, scale: 3}");
  EXPECT_TRUE(noise.noise_is_scale);
  EXPECT_EQ(noise.noise_scale, 3);
  const FaultSpec noise_sigma = faultFrom("{sensor: baro, kind: noise, sigma: 0.5}");
  EXPECT_FALSE(noise_sigma.noise_is_scale);
  EXPECT_EQ(noise_sigma.sigma, 0.5);
  const FaultSpec glitch = faultFrom("{sensor: gps, kind: glitch, offset_m: [3, -4, 5]}");
  EXPECT_EQ(glitch.offset_m, (std::array<double, 3>{3, -4, 5}));
  EXPECT_EQ(glitch.describe(), "sensor gps glitch offset_m [3, -4, 5]");
  EXPECT_EQ(faultFrom("{sensor: mag, kind: interference, field: [0.1, 0, 0]}").field_gauss[0], 0.1);
  EXPECT_EQ(faultFrom("{sensor: mag, kind: interference, field_gauss: [0, 0.2, 0]}").field_gauss[1], 0.2);
  EXPECT_EQ(faultFrom("{sensor: gps, kind: delay, delay_s: 0.2}").delay_s, 0.2);
  EXPECT_EQ(faultFrom("{sensor: baro, kind: spike, magnitude: 5, period_s: 1}").magnitude, 5);
  EXPECT_EQ(faultFrom("{sensor: gps, kind: loss}").sensor_kind, SensorFaultKind::kLoss);
}

TEST(FaultSpecParse, LinkKinds) {
  const FaultSpec loss = faultFrom("{link: true, kind: loss, pct: 20}");
  EXPECT_EQ(loss.target, FaultTarget::kLink);
  EXPECT_EQ(loss.pct, 20);
  EXPECT_EQ(loss.describe(), "link loss pct 20");
  EXPECT_EQ(faultFrom("{link: true, kind: delay, delay_s: 0.05}").delay_s, 0.05);
  EXPECT_EQ(faultFrom("{link: true, kind: corrupt, pct: 1}").link_kind, LinkFaultKind::kCorrupt);
  EXPECT_EQ(faultFrom("{link: true, kind: duplicate, pct: 5}").link_kind, LinkFaultKind::kDuplicate);
}

TEST(FaultSpecErrors, Target) {
  EXPECT_EQ(err("{motor: 7, kind: off}"), at(".motor", "channel 7 out of range 0..3"));
  EXPECT_EQ(err("{motor: -1, kind: off}"), at(".motor", "channel -1 out of range 0..3"));
  EXPECT_EQ(err("{kind: off}"), at("", "expected one of motor, sensor or link"));
  EXPECT_EQ(err("{motor: 1, sensor: baro, kind: off}"),
            at(".sensor", "only one of motor, sensor or link may be given (already motor)"));
  EXPECT_EQ(err("{motor: 1}"), at(".kind", "missing (required)"));
  EXPECT_EQ(err("{sensor: imu.foo, kind: bias, value: 1}"),
            at(".sensor", "unknown sensor \"imu.foo\" (expected imu, imu.gyro, imu.accel, baro, mag or gps, "
                          "optionally with .x, .y or .z; imu.gyro, imu.accel, mag and gps take axes)"));
  EXPECT_EQ(err("{sensor: baro.x, kind: bias, value: 1}").substr(0, 60),
            at(".sensor", "unknown sensor \"baro.x\"").substr(0, 60));
  EXPECT_EQ(err("{link: false, kind: loss, pct: 2}"),
            at(".link", "expected true (a link fault acts on the HIL link)"));
}

TEST(FaultSpecErrors, Kinds) {
  EXPECT_EQ(err("{motor: 1, kind: explode}"),
            at(".kind", "unknown motor fault kind \"explode\" (expected off, loss, stuck, limit, lag, "
                        "noise, intermittent, prop_damage, reversed)"));
  EXPECT_EQ(err("{sensor: imu.gyro, kind: glitch, offset_m: [1, 2, 3]}"),
            at(".kind", "kind \"glitch\" does not apply to imu.gyro (kinds for imu.gyro: bias, drift, "
                        "noise, scale, stuck, spike)"));
  EXPECT_EQ(err("{sensor: imu.gyro.x, kind: dropout}"),
            at(".kind", "kind \"dropout\" does not apply to imu.gyro.x (kinds for imu.gyro.x: bias, drift, "
                        "noise, scale, stuck, spike)"));
  EXPECT_EQ(err("{sensor: gps, kind: scale, factor: 2}"),
            at(".kind", "kind \"scale\" does not apply to gps (kinds for gps: bias, drift, noise, stuck, "
                        "spike, dropout, delay, glitch, loss)"));
  EXPECT_NE(err("{sensor: mag.x, kind: interference, field: [1, 0, 0]}").find("does not apply to mag.x"),
            std::string::npos);
  EXPECT_EQ(err("{sensor: baro, kind: wobble}"),
            at(".kind", "unknown sensor fault kind \"wobble\" (expected bias, drift, noise, scale, stuck, "
                        "dropout, spike, delay, glitch, loss, interference)"));
  EXPECT_EQ(err("{link: true, kind: jam}"),
            at(".kind", "unknown link fault kind \"jam\" (expected loss, delay, corrupt, duplicate)"));
}

TEST(FaultSpecErrors, MissingAndExtraParameters) {
  EXPECT_EQ(err("{motor: 1, kind: loss}"), at(".effectiveness", "missing (required)"));
  EXPECT_EQ(err("{motor: 1, kind: loss, effectiveness: 0.5, value: 2}"),
            at(".value", "unknown key (allowed: motor, kind, id, duration_s, ramp_s, effectiveness)"));
  EXPECT_EQ(err("{motor: 1, kind: off, sigma: 2}"),
            at(".sigma", "unknown key (allowed: motor, kind, id, duration_s, ramp_s)"));
  EXPECT_EQ(err("{sensor: imu.gyro, kind: bias}"), at(".value", "missing (required)"));
  EXPECT_EQ(err("{sensor: imu.gyro, kind: noise}"),
            at(".scale", "give exactly one of scale (x the sensor's own sigma) or sigma (sensor units)"));
  EXPECT_EQ(err("{sensor: imu.gyro, kind: noise, scale: 1, sigma: 2}"),
            at(".sigma", "give exactly one of scale (x the sensor's own sigma) or sigma (sensor units)"));
  EXPECT_EQ(err("{sensor: gps, kind: glitch, offset_m: [1, 2]}"),
            at(".offset_m", "expected a list of 3 numbers, got a list of 2"));
  EXPECT_EQ(err("{link: true, kind: loss}"), at(".pct", "missing (required)"));
}

TEST(FaultSpecErrors, BadValues) {
  EXPECT_EQ(err("{motor: 1, kind: loss, effectiveness: 1.5}"),
            at(".effectiveness", "must be within [0, 1], got 1.5"));
  EXPECT_EQ(err("{motor: 1, kind: loss, effectiveness: -0.1}"),
            at(".effectiveness", "must be within [0, 1], got -0.1"));
  EXPECT_EQ(err("{motor: 1, kind: intermittent, period_s: 1, duty: 0}"),
            at(".duty", "must be within (0, 1], got 0"));
  EXPECT_EQ(err("{motor: 1, kind: intermittent, period_s: 1, duty: 1.2}"),
            at(".duty", "must be within (0, 1], got 1.2"));
  EXPECT_EQ(err("{motor: 1, kind: intermittent, period_s: 0, duty: 0.5}"),
            at(".period_s", "must be positive, got 0"));
  EXPECT_EQ(err("{motor: 1, kind: limit, omega_max_radps: 1200}"),
            at(".omega_max_radps", "must be within [0, 1100], got 1200"));
  EXPECT_EQ(err("{motor: 1, kind: lag, tau_scale: 0}"), at(".tau_scale", "must be positive, got 0"));
  EXPECT_EQ(err("{motor: 1, kind: noise, sigma: -1}"), at(".sigma", "must not be negative, got -1"));
  EXPECT_EQ(err("{motor: 1, kind: stuck, command: 2}"), at(".command", "must be within [0, 1], got 2"));
  EXPECT_EQ(err("{motor: 1, kind: off, duration_s: -1}"), at(".duration_s", "must be positive, got -1"));
  EXPECT_EQ(err("{motor: 1, kind: off, ramp_s: -1}"), at(".ramp_s", "must not be negative, got -1"));
  EXPECT_EQ(err("{motor: 1, kind: reversed, ramp_s: 1}"),
            at(".ramp_s", "kind reversed has no magnitude to ramp"));
  EXPECT_EQ(err("{sensor: imu, kind: dropout, ramp_s: 1}"),
            at(".ramp_s", "kind dropout has no magnitude to ramp"));
  EXPECT_EQ(err("{sensor: gps, kind: delay, delay_s: 0}"), at(".delay_s", "must be positive, got 0"));
  EXPECT_EQ(err("{link: true, kind: loss, pct: 120}"), at(".pct", "must be within [0, 100], got 120"));
  EXPECT_EQ(err("{motor: 1, kind: off, id: all}"),
            at(".id", "\"all\" is reserved (clear: all clears every fault)"));
  EXPECT_EQ(err("{motor: 1, kind: off, id: \"a b\"}"),
            at(".id", "expected letters, digits, _ or -, got \"a b\""));
  EXPECT_EQ(err("{motor: x, kind: off}"), at(".motor", "expected an integer, got \"x\""));
}

TEST(FaultSpecErrors, WhatSizesABufferOrACountOfTicksIsBounded) {
  // A delay keeps every tick of its span: 1e9 s aborted the ASan build and ended the release
  // build with std::bad_alloc; 5e4 s took 3.1 GB. At most 10 s, for sensors and the link.
  EXPECT_NO_THROW(faultFrom("{sensor: baro, kind: delay, delay_s: 10}"));
  const std::string delay = "must be at most 10 s (a delay keeps every physics tick of its span in a buffer), got ";
  EXPECT_EQ(err("{sensor: baro, kind: delay, delay_s: 1e9}"), at(".delay_s", delay + "1e9"));
  EXPECT_EQ(err("{sensor: imu, kind: delay, delay_s: 5e4}"), at(".delay_s", delay + "5e4"));
  EXPECT_EQ(err("{link: true, kind: delay, delay_s: 10.5}"), at(".delay_s", delay + "10.5"));
  // Times become tick counts: beyond 1e7 s they would overflow them at fast physics rates.
  const std::string time = "must be at most 1e7 s (115 days), got ";
  EXPECT_EQ(err("{motor: 1, kind: off, duration_s: 1e300}"), at(".duration_s", time + "1e300"));
  EXPECT_EQ(err("{motor: 1, kind: loss, effectiveness: 0.5, ramp_s: 2e7}"), at(".ramp_s", time + "2e7"));
  EXPECT_EQ(err("{motor: 1, kind: intermittent, period_s: 1e8, duty: 0.5}"), at(".period_s", time + "1e8"));
  EXPECT_EQ(err("{sensor: mag, kind: spike, magnitude: 1, period_s: 1e8}"), at(".period_s", time + "1e8"));
}

}  // namespace
}  // namespace quadsim
