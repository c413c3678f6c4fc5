// Flight metrics (scenarios/metrics.h) on hand-made FlightRecords whose answers are known
// in closed form, and the expectation messages of checkExpectations (the text a failed CI
// run prints).
#include "engine/sim/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/core/euler.h"

namespace quadsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A sample at t with the vehicle at p and the set point at sp.
MetricSample sampleAt(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& sp,
                      bool flying = true) {
  MetricSample s;
  s.t_s = t;
  s.p_WB = p;
  s.sp_p_W = sp;
  s.flying = flying;
  return s;
}

// An altitude-only sample (set point at the same place: no position error).
MetricSample altitudeAt(double t, double z) {
  return sampleAt(t, Eigen::Vector3d(0, 0, z), Eigen::Vector3d(0, 0, z));
}

// A record sampled at 100 Hz from t = 0 to t_end with altitude z(t), and one step.
template <typename F>
FlightRecord stepResponse(double t_end, const AltitudeStep& step, F z_of_t) {
  FlightRecord r;
  const int n = static_cast<int>(std::lround(t_end * 100));
  for (int k = 0; k <= n; ++k) {
    const double t = k / 100.0;
    r.samples.push_back(altitudeAt(t, z_of_t(k)));
  }
  r.steps.push_back(step);
  return r;
}

Window window(double a, double b) { return std::make_pair(a, b); }

// ---------------------------------------------------------------- attitude errors

TEST(MetricRms, RollAndPitchAgainstTheControllersTarget) {
  // GIVEN two flying samples with roll errors 3 and 4 deg against the target and pitch
  // errors -6 and 8 deg, and a disarmed sample with a huge error that must not count.
  FlightRecord r;
  const double targets[] = {degToRad(10), degToRad(-5)};
  const double roll_err[] = {3, 4};
  const double pitch_err[] = {-6, 8};
  for (int i = 0; i < 2; ++i) {
    MetricSample s = altitudeAt(i, 1);
    s.target_roll_rad = targets[i];
    s.target_pitch_rad = -targets[i];
    s.rpy_rad = {targets[i] + degToRad(roll_err[i]), -targets[i] + degToRad(pitch_err[i]), 0};
    r.samples.push_back(s);
  }
  MetricSample idle = altitudeAt(2, 0);
  idle.flying = false;
  idle.rpy_rad = {degToRad(90), degToRad(90), 0};
  r.samples.push_back(idle);

  // THEN rms = sqrt((3^2 + 4^2) / 2) and sqrt((6^2 + 8^2) / 2) degrees.
  EXPECT_NEAR(computeMetric("rms_roll_error_deg", r, std::nullopt), std::sqrt(12.5), 1e-9);
  EXPECT_NEAR(computeMetric("rms_pitch_error_deg", r, std::nullopt), std::sqrt(50.0), 1e-9);
}

TEST(MetricRms, YawErrorWrapsAcrossPlusMinus180) {
  // GIVEN the vehicle at yaw 179 deg with the set point at -179 deg (2 deg apart, not 358),
  // then at -178 deg against +178 deg (4 deg apart).
  FlightRecord r;
  MetricSample a = altitudeAt(0, 1);
  a.rpy_rad.z() = degToRad(179);
  a.sp_yaw_rad = degToRad(-179);
  MetricSample b = altitudeAt(1, 1);
  b.rpy_rad.z() = degToRad(-178);
  b.sp_yaw_rad = degToRad(178);
  r.samples = {a, b};
  EXPECT_NEAR(computeMetric("rms_yaw_error_deg", r, std::nullopt), std::sqrt((4.0 + 16.0) / 2), 1e-9);
}

// ---------------------------------------------------------------- position errors

TEST(MetricPosition, RmsMaxAndFinalCountOnlyFlyingSamples) {
  // GIVEN flying samples with position errors 1, 2 (a 3-4-5 split: |(1.2, 1.6, 0)| = 2)
  // and 2, then a grounded, disarmed sample 100 m off (the set point columns of a
  // disarmed vehicle mean nothing).
  FlightRecord r;
  r.samples.push_back(sampleAt(0, {0, 0, 5}, {0, 0, 4}));
  r.samples.push_back(sampleAt(1, {1.2, 1.6, 5}, {0, 0, 5}));
  r.samples.push_back(sampleAt(2, {0, 2, 5}, {0, 0, 5}));
  r.samples.push_back(sampleAt(3, {100, 0, 0}, {0, 0, 0}, /*flying=*/false));

  EXPECT_NEAR(computeMetric("rms_position_error_m", r, std::nullopt), std::sqrt(9.0 / 3), 1e-12);
  EXPECT_NEAR(computeMetric("max_position_error_m", r, std::nullopt), 2.0, 1e-12);
  EXPECT_NEAR(computeMetric("final_position_error_m", r, std::nullopt), 2.0, 1e-12);
  EXPECT_NEAR(computeMetric("max_altitude_error_m", r, std::nullopt), 1.0, 1e-12);
  // Altitude, speed and tilt metrics read every sample, flying or not.
  EXPECT_DOUBLE_EQ(computeMetric("final_altitude_m", r, std::nullopt), 0.0);
  EXPECT_DOUBLE_EQ(computeMetric("max_altitude_m", r, std::nullopt), 5.0);
}

TEST(MetricWindow, IncludesBothEndPoints) {
  // GIVEN altitudes z = 10 t at t = 0, 1, 2, 3 with the set point 1 m below each.
  FlightRecord r;
  for (int t = 0; t <= 3; ++t) {
    MetricSample s = sampleAt(t, {0, 0, 10.0 * t}, {0, 0, 10.0 * t - t});
    s.v_WB_W = {0, 0, static_cast<double>(t)};
    s.tilt_rad = degToRad(t);
    r.samples.push_back(s);
  }
  // WHEN the window is [1, 2] THEN samples 1 and 2 count, 0 and 3 do not.
  const Window w = window(1, 2);
  EXPECT_DOUBLE_EQ(computeMetric("max_altitude_m", r, w), 20.0);
  EXPECT_DOUBLE_EQ(computeMetric("final_altitude_m", r, w), 20.0);
  EXPECT_DOUBLE_EQ(computeMetric("final_speed_mps", r, w), 2.0);
  EXPECT_DOUBLE_EQ(computeMetric("max_speed_mps", r, w), 2.0);
  EXPECT_NEAR(computeMetric("max_tilt_deg", r, w), 2.0, 1e-12);
  EXPECT_NEAR(computeMetric("rms_position_error_m", r, w), std::sqrt((1.0 + 4.0) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(computeMetric("max_position_error_m", r, w), 2.0);
  // A window holding only its end point still has that sample.
  EXPECT_DOUBLE_EQ(computeMetric("max_altitude_m", r, window(2.5, 3)), 30.0);
  // Without a window every sample counts.
  EXPECT_DOUBLE_EQ(computeMetric("max_altitude_m", r, std::nullopt), 30.0);
}

// ---------------------------------------------------------------- step response

TEST(MetricStep, OvershootOfASecondOrderResponseMatchesClosedForm) {
  // GIVEN a step 0 -> 10 m at t = 2 s answered by the exact under-damped second-order
  // response z = 10 (1 - e^(-zeta wn tau) (cos wd tau + zeta / sqrt(1 - zeta^2) sin wd tau)),
  // zeta = 0.3, wd = pi rad/s, so the peak is at tau = pi / wd = 1 s, on a 100 Hz sample.
  const double zeta = 0.3, wd = kPi, wn = wd / std::sqrt(1 - zeta * zeta);
  const auto z = [&](int k) {
    if (k < 200) return 0.0;
    const double tau = (k - 200) / 100.0;
    return 10 * (1 - std::exp(-zeta * wn * tau) *
                         (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau)));
  };
  const FlightRecord r = stepResponse(20, {2.0, 0.0, 10.0}, z);
  // THEN overshoot = 100 exp(-pi zeta / sqrt(1 - zeta^2)) = 37.23 %.
  const double expected = 100 * std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(computeMetric("overshoot_pct", r, std::nullopt), expected, 1e-9);
  EXPECT_NEAR(expected, 37.23, 0.01);
  // A window that ends before the peak sees less of it: up to tau = 0.8 s only (rising).
  EXPECT_NEAR(computeMetric("overshoot_pct", r, window(0, 2.8)), 100 * (z(280) - 10) / 10, 1e-9);
  EXPECT_LT(computeMetric("overshoot_pct", r, window(0, 2.8)), expected);
}

TEST(MetricStep, FirstOrderSettlesAtTauLn20AndDoesNotOvershoot) {
  // GIVEN a step 2 -> 12 m at t = 1 s answered by z = 12 - 10 e^(-tau / T), T = 0.5 s.
  const double T = 0.5;
  const auto z = [&](int k) { return k < 100 ? 2.0 : 12 - 10 * std::exp(-((k - 100) / 100.0) / T); };
  const FlightRecord r = stepResponse(10, {1.0, 2.0, 12.0}, z);
  // THEN the error leaves the 5 % band (0.5 m) for good at tau = T ln 20 = 1.4979 s; the
  // metric is the last 100 Hz sample outside the band, at most one period earlier.
  const double settle = computeMetric("settle_time_s", r, std::nullopt);
  EXPECT_LE(settle, T * std::log(20.0));
  EXPECT_GT(settle, T * std::log(20.0) - 0.01);
  EXPECT_NEAR(settle, 1.49, 1e-9);
  EXPECT_DOUBLE_EQ(computeMetric("overshoot_pct", r, std::nullopt), 0.0);
}

TEST(MetricStep, SettleBandIsAtLeastFiveCentimetres) {
  // GIVEN a 0.2 m step: 5 % would be 1 cm, but the band is 5 cm.
  // z = 0.2 (1 - e^-tau): the error 0.2 e^-tau drops below 0.05 at tau = ln 4 = 1.386 s.
  const auto z = [&](int k) { return 0.2 * (1 - std::exp(-k / 100.0)); };
  const FlightRecord r = stepResponse(10, {0.0, 0.0, 0.2}, z);
  const double settle = computeMetric("settle_time_s", r, std::nullopt);
  EXPECT_LE(settle, std::log(4.0));
  EXPECT_GT(settle, std::log(4.0) - 0.01);
}

TEST(MetricStep, DownwardStepOvershootIsTheUndershoot) {
  // GIVEN a step 10 -> 0 m (span -10) whose response dips to -1 m: overshoot 10 %.
  const auto z = [&](int k) { return k < 100 ? 10.0 : (k < 300 ? -1.0 : 0.0); };
  const FlightRecord r = stepResponse(5, {0.0, 10.0, 0.0}, z);
  EXPECT_NEAR(computeMetric("overshoot_pct", r, std::nullopt), 10.0, 1e-9);
}

TEST(MetricStep, NeverSettledIsInfinite) {
  // GIVEN an undamped oscillation of +-2 m about the 10 m target (band 0.5 m).
  const auto z = [&](int k) { return 10 + 2 * std::sin(2 * kPi * k / 100.0 + 0.3); };
  const FlightRecord r = stepResponse(10, {0.0, 0.0, 10.0}, z);
  EXPECT_EQ(computeMetric("settle_time_s", r, std::nullopt), kInf);
  EXPECT_EQ(computeMetric("settle_time_s", r, window(0, 5)), kInf);
}

TEST(MetricStep, NeverSettledIsInfiniteWhenTheRunEndsInsideTheWindow) {
  // GIVEN a run that ended at 5 s (a crash with end_on_crash, or a --set duration_s)
  // still 1 m off its target, and an expectation window [0, 30] written for the full run.
  const auto z = [&](int k) { return k < 100 ? 0.0 : 9.0; };
  const FlightRecord r = stepResponse(5, {1.0, 0.0, 10.0}, z);
  // THEN the altitude never settled: no sample after the last one outside the band.
  EXPECT_EQ(computeMetric("settle_time_s", r, window(0, 30)), kInf);
}

TEST(MetricStep, UsesTheLastStepInsideTheWindowElseTheLastBefore) {
  // GIVEN a step 0 -> 5 at 1 s, settled from 2 s; a zero-span step at 3 s (ignored);
  // a step 5 -> 8 at 4 s answered with 1 m of overshoot.
  FlightRecord r;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 100.0;
    double z = 0;
    if (t >= 1) z = t < 2 ? 2.5 : 5.0;
    if (t >= 4) z = t < 5 ? 9.0 : 8.0;
    r.samples.push_back(altitudeAt(t, z));
  }
  r.steps = {{1.0, 0.0, 5.0}, {3.0, 5.0, 5.0}, {4.0, 5.0, 8.0}};
  EXPECT_NEAR(computeMetric("settle_time_s", r, window(0, 3.5)), 0.99, 1e-9);
  EXPECT_DOUBLE_EQ(computeMetric("overshoot_pct", r, window(0, 3.5)), 0.0);
  EXPECT_NEAR(computeMetric("overshoot_pct", r, std::nullopt), 100.0 / 3, 1e-9);
  EXPECT_NEAR(computeMetric("settle_time_s", r, window(3.5, 10)), 0.99, 1e-9);
  // A window after the last step still reads that step.
  EXPECT_NEAR(computeMetric("overshoot_pct", r, window(4.5, 10)), 100.0 / 3, 1e-9);
}

// ---------------------------------------------------------------- touchdowns and crash

FlightRecord threeTouchdowns() {
  FlightRecord r;
  for (int t = 0; t <= 40; ++t) r.samples.push_back(altitudeAt(t, 1));
  r.touchdowns = {{5, 1.0, 0.9}, {20, 0.4, 0.3}, {30, 0.7, 0.6}};
  return r;
}

TEST(MetricTouchdown, LandingSpeedIsTheLastTouchdownInTheWindow) {
  const FlightRecord r = threeTouchdowns();
  EXPECT_DOUBLE_EQ(computeMetric("landing_speed_mps", r, std::nullopt), 0.7);
  EXPECT_DOUBLE_EQ(computeMetric("landing_speed_mps", r, window(0, 25)), 0.4);
  EXPECT_DOUBLE_EQ(computeMetric("landing_speed_mps", r, window(0, 20)), 0.4);
  EXPECT_TRUE(std::isnan(computeMetric("landing_speed_mps", r, window(6, 19))));
}

TEST(MetricTouchdown, TimeToGroundCountsFromTheWindowStart) {
  const FlightRecord r = threeTouchdowns();
  EXPECT_DOUBLE_EQ(computeMetric("time_to_ground_s", r, std::nullopt), 5.0);
  EXPECT_DOUBLE_EQ(computeMetric("time_to_ground_s", r, window(10, 40)), 10.0);
  EXPECT_DOUBLE_EQ(computeMetric("time_to_ground_s", r, window(20, 40)), 0.0);
  EXPECT_TRUE(std::isnan(computeMetric("time_to_ground_s", r, window(31, 40))));
}

TEST(MetricCrash, CrashedRespectsTheWindow) {
  FlightRecord r = threeTouchdowns();
  EXPECT_EQ(computeMetric("crashed", r, std::nullopt), 0.0);
  r.crash = CrashRecord{12, "impact at 5 m/s (limit 3)", 5, 0};
  EXPECT_EQ(computeMetric("crashed", r, std::nullopt), 1.0);
  EXPECT_EQ(computeMetric("crashed", r, window(0, 10)), 0.0);
  EXPECT_EQ(computeMetric("crashed", r, window(10, 12)), 1.0);
  EXPECT_EQ(computeMetric("crashed", r, window(12, 20)), 1.0);
  EXPECT_EQ(computeMetric("crashed", r, window(13, 20)), 0.0);
  EXPECT_TRUE(isBooleanMetric("crashed"));
  EXPECT_FALSE(isBooleanMetric("max_altitude_m"));
}

TEST(MetricNaN, NothingToMeasureIsNaN) {
  const FlightRecord empty;
  for (const std::string& name : knownMetrics()) {
    if (name == "crashed") continue;
    EXPECT_TRUE(std::isnan(computeMetric(name, empty, std::nullopt))) << name;
  }
  EXPECT_EQ(computeMetric("crashed", empty, std::nullopt), 0.0);

  // Samples, but none flying: the error metrics have nothing, the altitude metrics do.
  FlightRecord grounded;
  MetricSample s = altitudeAt(0, 0.05);
  s.flying = false;
  grounded.samples = {s};
  EXPECT_TRUE(std::isnan(computeMetric("rms_position_error_m", grounded, std::nullopt)));
  EXPECT_TRUE(std::isnan(computeMetric("rms_roll_error_deg", grounded, std::nullopt)));
  EXPECT_TRUE(std::isnan(computeMetric("max_position_error_m", grounded, std::nullopt)));
  EXPECT_TRUE(std::isnan(computeMetric("final_position_error_m", grounded, std::nullopt)));
  EXPECT_DOUBLE_EQ(computeMetric("final_altitude_m", grounded, std::nullopt), 0.05);
  // No samples in the window.
  EXPECT_TRUE(std::isnan(computeMetric("max_altitude_m", grounded, window(1, 2))));
  // No step: no overshoot, no settle time.
  EXPECT_TRUE(std::isnan(computeMetric("overshoot_pct", grounded, std::nullopt)));
  EXPECT_TRUE(std::isnan(computeMetric("settle_time_s", grounded, std::nullopt)));
  EXPECT_TRUE(std::isnan(computeMetric("no_such_metric", grounded, std::nullopt)));
}

// ---------------------------------------------------------------- expectations

Expectation expectation(const std::string& metric, Expectation::Op op, double value,
                        const std::string& text, const Window& w = std::nullopt) {
  Expectation e;
  e.metric = metric;
  e.op = op;
  e.value = value;
  e.text = text;
  e.window_s = w;
  e.where = "scenarios/x.yaml:9";
  return e;
}

// Altitudes 0.42 m at t = 0 and 0.3 m at t = 1 (max 0.42, final 0.3).
FlightRecord twoAltitudes() {
  FlightRecord r;
  r.samples = {altitudeAt(0, 0.42), altitudeAt(1, 0.3)};
  return r;
}

TEST(ExpectMessage, BelowAndAbove) {
  const FlightRecord r = twoAltitudes();
  const std::vector<Expectation> es = {
      expectation("max_altitude_m", Expectation::Op::kBelow, 0.3, "below 0.3"),
      expectation("max_altitude_m", Expectation::Op::kBelow, 0.5, "below 0.5"),
      expectation("max_altitude_m", Expectation::Op::kAbove, 1, "above 1", window(0, 1)),
      expectation("max_altitude_m", Expectation::Op::kAbove, 0.4, "above 0.4"),
  };
  const std::vector<ExpectationResult> out = checkExpectations(es, r);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_FALSE(out[0].passed);
  EXPECT_DOUBLE_EQ(out[0].actual, 0.42);
  EXPECT_EQ(out[0].expectation, &es[0]);
  EXPECT_EQ(out[0].message, "max_altitude_m = 0.42, not below 0.3 (by 0.12)");
  EXPECT_TRUE(out[1].passed);
  EXPECT_EQ(out[1].message, "max_altitude_m = 0.42, below 0.5");
  EXPECT_FALSE(out[2].passed);
  EXPECT_EQ(out[2].message, "max_altitude_m over [0, 1] s = 0.42, not above 1 (by 0.58)");
  EXPECT_TRUE(out[3].passed);
  EXPECT_EQ(out[3].message, "max_altitude_m = 0.42, above 0.4");
  // Exactly on the bound is not below it.
  const auto on_bound =
      checkExpectations({expectation("final_altitude_m", Expectation::Op::kBelow, 0.3, "below 0.3")}, r);
  EXPECT_FALSE(on_bound[0].passed);
  EXPECT_EQ(on_bound[0].message, "final_altitude_m = 0.3, not below 0.3 (by 0)");
}

TEST(ExpectMessage, EqualsOnABoolean) {
  FlightRecord r = twoAltitudes();
  const std::vector<Expectation> es = {
      expectation("crashed", Expectation::Op::kEquals, 0, "equals false")};
  auto out = checkExpectations(es, r);
  EXPECT_TRUE(out[0].passed);
  EXPECT_EQ(out[0].message, "crashed = false, equals false");
  r.crash = CrashRecord{0.5, "impact at 9 m/s (limit 3)", 9, 0};
  out = checkExpectations(es, r);
  EXPECT_FALSE(out[0].passed);
  EXPECT_EQ(out[0].message, "crashed = true, not equals false");
  // A crash outside the window is not one.
  const std::vector<Expectation> windowed = {
      expectation("crashed", Expectation::Op::kEquals, 0, "equals false", window(0.6, 1))};
  out = checkExpectations(windowed, r);
  EXPECT_TRUE(out[0].passed);
  EXPECT_EQ(out[0].message, "crashed over [0.6, 1] s = false, equals false");
}

TEST(Metrics, PerRotorMeansAndSpreadReadTheirChannel) {
  // GIVEN three samples of a two-rotor record, the first one on the ground (not flying),
  // with throttle and speed per channel stored flat in sample order
  FlightRecord r;
  r.channels = 2;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  r.samples = {sampleAt(0, o, o, false), sampleAt(1, o, o), sampleAt(2, o, o)};
  r.cmd = {0.0, 0.0, 0.4, 0.5, 0.6, 0.7};
  r.omega_radps = {100, 200, 300, 400, 500, 600};
  // THEN mean_cmd counts flying samples only, the speeds count every sample
  EXPECT_DOUBLE_EQ(computeMetric("mean_cmd1", r, std::nullopt), 0.6);
  EXPECT_DOUBLE_EQ(computeMetric("mean_omega0_radps", r, std::nullopt), 300);
  EXPECT_NEAR(computeMetric("std_omega1_radps", r, std::nullopt), std::sqrt(80000.0 / 3), 1e-9);
  EXPECT_DOUBLE_EQ(computeMetric("mean_omega1_radps", r, Window{{1.5, 2.5}}), 600);
  // AND a channel the vehicle does not have has no value
  EXPECT_TRUE(std::isnan(computeMetric("mean_cmd2", r, std::nullopt)));
}

TEST(ExpectMessage, Within) {
  const FlightRecord r = twoAltitudes();
  Expectation below_lo = expectation("final_altitude_m", Expectation::Op::kWithin, 0, "within [0.5, 1]");
  below_lo.lo = 0.5;
  below_lo.hi = 1;
  Expectation above_hi = expectation("max_altitude_m", Expectation::Op::kWithin, 0, "within [0, 0.4]");
  above_hi.lo = 0;
  above_hi.hi = 0.4;
  Expectation inside = expectation("max_altitude_m", Expectation::Op::kWithin, 0, "within [0.42, 0.5]");
  inside.lo = 0.42;
  inside.hi = 0.5;
  const auto out = checkExpectations({below_lo, above_hi, inside}, r);
  EXPECT_FALSE(out[0].passed);
  EXPECT_EQ(out[0].message, "final_altitude_m = 0.3, not within [0.5, 1] (by 0.2)");
  EXPECT_FALSE(out[1].passed);
  EXPECT_EQ(out[1].message, "max_altitude_m = 0.42, not within [0, 0.4] (by 0.02)");
  EXPECT_TRUE(out[2].passed);  // the bounds belong to the interval
  EXPECT_EQ(out[2].message, "max_altitude_m = 0.42, within [0.42, 0.5]");
}

TEST(ExpectMessage, NoValueFailsAndSaysSo) {
  const FlightRecord r = twoAltitudes();
  const auto out = checkExpectations(
      {expectation("landing_speed_mps", Expectation::Op::kBelow, 1, "below 1"),
       expectation("max_altitude_m", Expectation::Op::kAbove, 0, "above 0", window(5, 6))},
      r);
  EXPECT_FALSE(out[0].passed);
  EXPECT_TRUE(std::isnan(out[0].actual));
  EXPECT_EQ(out[0].message,
            "landing_speed_mps has no value (nothing in the window to measure), expected below 1");
  EXPECT_FALSE(out[1].passed);
  EXPECT_EQ(out[1].message,
            "max_altitude_m over [5, 6] s has no value (nothing in the window to measure), expected above 0");
}

TEST(ExpectMessage, InfiniteValueHasNoBy) {
  // GIVEN a step that never settles: settle_time_s = inf fails "below 5" without "(by inf)".
  const auto z = [&](int k) { return 10 + 2 * std::sin(2 * kPi * k / 100.0 + 0.3); };
  const FlightRecord r = stepResponse(10, {0.0, 0.0, 10.0}, z);
  const auto out =
      checkExpectations({expectation("settle_time_s", Expectation::Op::kBelow, 5, "below 5")}, r);
  EXPECT_FALSE(out[0].passed);
  EXPECT_EQ(out[0].message, "settle_time_s = inf, not below 5");
}

TEST(MetricLanding, TheLandingSpeedIsTheFirstTouchdownOfTheLastLandingAndBouncesCount) {
  FlightRecord r;
  // A landing at 20 s (0.5 m/s) with two bounces, then a second landing at 40 s (0.3 m/s).
  r.touchdowns = {{20.0, 0.5, 0.5, false}, {20.2, 0.1, 0.1, true}, {20.3, 0.02, 0.02, true}, {40.0, 0.3, 0.3, false}};
  EXPECT_DOUBLE_EQ(computeMetric("landing_speed_mps", r, std::nullopt), 0.3);
  EXPECT_DOUBLE_EQ(computeMetric("landing_bounces", r, std::nullopt), 0);
  EXPECT_DOUBLE_EQ(computeMetric("landing_speed_mps", r, window(10, 30)), 0.5);
  EXPECT_DOUBLE_EQ(computeMetric("landing_bounces", r, window(10, 30)), 2);
  // A window with only bounces in it has no landing.
  EXPECT_TRUE(std::isnan(computeMetric("landing_speed_mps", r, window(20.1, 30))));
  // The time to ground is to the first landing, not to a bounce.
  EXPECT_DOUBLE_EQ(computeMetric("time_to_ground_s", r, window(20.1, 50)), 40.0 - 20.1);
}

// ---- The link metrics: what the controller's link counted, between the window's ends ----

TEST(LinkMetrics, FailsafePercentAndTimeoutsOverTheRunAndAWindow) {
  // GIVEN 10 exchanges a second from t = 0, the failsafe on for every exchange from t = 5 on
  // (one stretch begun by a timeout each second).
  FlightRecord r;
  for (int t = 0; t <= 10; ++t) {
    MetricSample s = altitudeAt(t, 1);
    s.link.exchanges = static_cast<uint64_t>(10 * t);
    s.link.failsafe_exchanges = static_cast<uint64_t>(t > 5 ? 10 * (t - 5) : 0);
    s.link.timeouts = static_cast<uint64_t>(t > 5 ? t - 5 : 0);
    r.samples.push_back(s);
  }
  // THEN over the run: 50 of 100 exchanges, 5 timeouts; over [6, 10]: what came after the
  // sample at 5 (the last before the window), 50 of 50; before the failsafe: none.
  EXPECT_DOUBLE_EQ(computeMetric("link_failsafe_pct", r, std::nullopt), 50.0);
  EXPECT_DOUBLE_EQ(computeMetric("link_timeouts", r, std::nullopt), 5.0);
  EXPECT_DOUBLE_EQ(computeMetric("link_failsafe_pct", r, window(6, 10)), 100.0);
  EXPECT_DOUBLE_EQ(computeMetric("link_timeouts", r, window(6, 10)), 5.0);
  EXPECT_DOUBLE_EQ(computeMetric("link_failsafe_pct", r, window(0, 5)), 0.0);
  EXPECT_DOUBLE_EQ(computeMetric("link_timeouts", r, window(0, 5)), 0.0);
}

TEST(LinkMetrics, WithoutALinkBothAreZero) {
  // A built-in controller (or a vehicle never armed) exchanges nothing: 0 %, 0 timeouts.
  FlightRecord r;
  for (int t = 0; t <= 3; ++t) r.samples.push_back(altitudeAt(t, 1));
  EXPECT_EQ(computeMetric("link_failsafe_pct", r, std::nullopt), 0.0);
  EXPECT_EQ(computeMetric("link_timeouts", r, std::nullopt), 0.0);
  EXPECT_TRUE(isKnownMetric("link_failsafe_pct", 4));
  EXPECT_TRUE(isKnownMetric("link_timeouts", 4));
}

TEST(LinkMetrics, TheRunsLastTotalsCountAfterTheLastSample) {
  // The recorder adds the link's totals at the end of the run: exchanges after the last
  // 100 Hz sample count.
  MetricAccumulator pct("link_failsafe_pct", std::nullopt, 4);
  MetricAccumulator timeouts("link_timeouts", std::nullopt, 4);
  MetricSample s = altitudeAt(0, 1);
  s.link = {1, 0, 0};
  pct.addSample(s, {}, {});
  timeouts.addSample(s, {}, {});
  pct.addLink(0.005, {201, 200, 200});
  timeouts.addLink(0.005, {201, 200, 200});
  EXPECT_NEAR(pct.value(FlightFacts{}), 100.0 * 200 / 201, 1e-12);
  EXPECT_EQ(timeouts.value(FlightFacts{}), 200.0);
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

TEST(LinkMetrics, CommandsRefusedCountsTheAutopilotsRefusalsInTheWindow) {
  // GIVEN an autopilot that refused one command at t = 2 and two at t = 7.
  FlightRecord r;
  for (int t = 0; t <= 10; ++t) {
    MetricSample s = altitudeAt(t, 1);
    s.link.commands_refused = static_cast<uint64_t>(t >= 7 ? 3 : (t >= 2 ? 1 : 0));
    r.samples.push_back(s);
  }
  EXPECT_DOUBLE_EQ(computeMetric("commands_refused", r, std::nullopt), 3.0);
  EXPECT_DOUBLE_EQ(computeMetric("commands_refused", r, window(3, 10)), 2.0);
  EXPECT_DOUBLE_EQ(computeMetric("commands_refused", r, window(0, 1)), 0.0);
  EXPECT_TRUE(isKnownMetric("commands_refused", 4));
}

}  // namespace
}  // namespace quadsim
