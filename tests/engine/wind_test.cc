// Wind on its own (DESIGN.md §4): gust shapes and the mean exactly, the MIL-F-8785C
// low-altitude intensities against their closed forms, the exact discretisation of the
// Dryden filters, and the statistics of long seeded runs (std, autocorrelation, axes).
#include "engine/physics/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/physics/dryden.h"

namespace quadsim {
namespace {

constexpr double kKnot_mps = 1852.0 / 3600.0;
constexpr double kFoot_m = 0.3048;

// Tests of the intensity formulas.

TEST(DrydenIntensity, PresetsAtTenMetresMatchClosedForm) {
  // h = 10 m = 32.808 ft; 0.177 + 0.000823 h = 0.204001; sigma_w = 0.1 W20;
  // sigma_u = sigma_v = sigma_w / 0.204001^0.4; L_u = L_v = h / 0.204001^1.2; L_w = h.
  // Numbers computed by hand (Python) from the formulas in shared/reference/sensors.md.
  struct Case {
    TurbulenceKind kind;
    double w20_kt;
    double sigma_w_mps;
    double sigma_u_mps;
  };
  const Case cases[] = {{TurbulenceKind::kLight, 15, 0.7716666666666667, 1.4573925869125488},
                        {TurbulenceKind::kModerate, 30, 1.5433333333333334, 2.9147851738250976},
                        {TurbulenceKind::kSevere, 45, 2.3150000000000004, 4.372177760737647}};
  for (const Case& c : cases) {
    EXPECT_NEAR(drydenW20_mps(c.kind), c.w20_kt * kKnot_mps, 1e-12);
    TurbulenceConfig t;
    t.kind = c.kind;
    const DrydenParameters p = drydenParameters(t, 10.0);
    EXPECT_NEAR(p.sigma_mps.z(), c.sigma_w_mps, 1e-12);
    EXPECT_NEAR(p.sigma_mps.x(), c.sigma_u_mps, 1e-12);
    EXPECT_NEAR(p.sigma_mps.y(), c.sigma_u_mps, 1e-12);
    EXPECT_NEAR(p.length_m.x(), 67.365951224315, 1e-9);
    EXPECT_NEAR(p.length_m.y(), 67.365951224315, 1e-9);
    EXPECT_NEAR(p.length_m.z(), 10.0, 1e-12);
  }
}

TEST(DrydenIntensity, AltitudeIsClampedToTheLowAltitudeRange) {
  const double w20 = drydenW20_mps(TurbulenceKind::kModerate);
  // Below 10 ft: the values at 10 ft (L_w = h would reach 0).
  const DrydenParameters ground = drydenLowAltitude(w20, -3.0);
  const DrydenParameters ten_ft = drydenLowAltitude(w20, 10 * kFoot_m);
  EXPECT_EQ(ground.sigma_mps, ten_ft.sigma_mps);
  EXPECT_EQ(ground.length_m, ten_ft.length_m);
  EXPECT_NEAR(ten_ft.length_m.z(), 10 * kFoot_m, 1e-12);
  // At 1000 ft, 0.177 + 0.823 = 1: sigma_u = sigma_w and L_u = L_w = h; above it, the same.
  const DrydenParameters top = drydenLowAltitude(w20, 1000 * kFoot_m);
  const DrydenParameters above = drydenLowAltitude(w20, 5000.0);
  EXPECT_NEAR(top.sigma_mps.x(), top.sigma_mps.z(), 1e-12);
  EXPECT_NEAR(top.length_m.x(), 1000 * kFoot_m, 1e-9);
  EXPECT_EQ(above.sigma_mps, top.sigma_mps);
  EXPECT_EQ(above.length_m, top.length_m);
}

TEST(DrydenIntensity, ExplicitTakesSigmasAndOnlyTheScalesGiven) {
  TurbulenceConfig t;
  t.kind = TurbulenceKind::kExplicit;
  t.sigma_u_mps = 1.0;
  t.sigma_v_mps = 2.0;
  t.sigma_w_mps = 0.5;
  t.length_v_m = 42.0;
  const DrydenParameters p = drydenParameters(t, 10.0);
  EXPECT_EQ(p.sigma_mps, Eigen::Vector3d(1.0, 2.0, 0.5));
  EXPECT_NEAR(p.length_m.x(), 67.365951224315, 1e-9);  // formula
  EXPECT_EQ(p.length_m.y(), 42.0);                     // given
  EXPECT_NEAR(p.length_m.z(), 10.0, 1e-12);            // formula: L_w = h
}

// Tests of the discretisation.

TEST(DrydenDiscretisation, FirstOrderIsExactAndStationary) {
  for (const double theta : {1e-9, 1e-4, 0.3, 2.0, 30.0}) {
    const FirstOrderStep s(theta);
    EXPECT_DOUBLE_EQ(s.a, std::exp(-theta));
    EXPECT_NEAR(s.a * s.a + s.b * s.b, 1.0, 1e-15) << theta;
    EXPECT_GT(s.b, 0.0);
  }
}

TEST(DrydenDiscretisation, SecondOrderKeepsIdentityCovarianceForAnyStep) {
  // GIVEN the exact step of the unit-variance filter, WHEN the state has identity covariance,
  // THEN so does the next one: phi phi^T + q = I; and chol chol^T = q.
  for (const double theta : {1e-7, 1e-4, 1e-2, 0.5, 0.999999, 1.0, 1.000001, 3.0, 40.0}) {
    const SecondOrderStep s(theta);
    const Eigen::Matrix2d cov = s.phi * s.phi.transpose() + s.q;
    EXPECT_LT((cov - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-14) << theta;
    EXPECT_LT((s.chol * s.chol.transpose() - s.q).cwiseAbs().maxCoeff(), 1e-15) << theta;
    EXPECT_GT(s.chol(0, 0), 0.0) << theta;
    EXPECT_GT(s.chol(1, 1), 0.0) << theta;
  }
  // Small steps: q11 ~ 4 theta^3 / 3 would be lost in 1 - (phi phi^T)_11 at theta = 1e-7.
  const double theta = 1e-7;
  const SecondOrderStep s(theta);
  EXPECT_NEAR(s.q(0, 0) / (4 * theta * theta * theta / 3), 1.0, 1e-6);
  EXPECT_NEAR(s.q(1, 1) / (4 * theta), 1.0, 1e-6);
}

TEST(DrydenDiscretisation, SecondOrderOutputHasTheDrydenTransverseCorrelation) {
  // With identity stationary covariance, corr(y_k, y_{k+1}) = c phi c^T, which must be the
  // Dryden transverse correlation (1 - xi / 2L) exp(-xi / L) at xi / L = theta; var y = 1.
  const Eigen::RowVector2d c = secondOrderOutput();
  EXPECT_NEAR(c.squaredNorm(), 1.0, 1e-15);
  for (const double theta : {1e-3, 0.2, 1.0, 2.0, 5.0}) {
    const SecondOrderStep s(theta);
    const double r = c * s.phi * c.transpose();
    EXPECT_NEAR(r, (1 - theta / 2) * std::exp(-theta), 1e-14) << theta;
  }
}

// Tests of the gust shapes. dt = 1/1024 s and times on a binary grid make t = tick * dt
// exact, so the ramp values are exact too.

constexpr double kBinaryDt = 1.0 / 1024;

WindConfig oneGust(double start_s, double duration_s, double ramp_s,
                   const Eigen::Vector3d& peak_mps) {
  WindConfig w;
  w.gusts.push_back(GustConfig{start_s, duration_s, ramp_s, peak_mps});
  return w;
}

Eigen::Vector3d windAt(Wind& wind, double t_s) {
  return wind.velocity(static_cast<int64_t>(std::llround(t_s / wind.dt_s())),
                       Eigen::Vector3d(0, 0, 5));
}

TEST(GustShape, RampedGustIsATrapezoid) {
  // Start 1 s, ramp 0.5 s up, plateau 1.5..2.5 s, ramp down 2.5..3 s, end 3 s.
  const Eigen::Vector3d peak(4.0, -2.0, 1.0);
  Wind wind(oneGust(1.0, 2.0, 0.5, peak), 7, kBinaryDt);
  EXPECT_EQ(windAt(wind, 0.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(windAt(wind, 0.5), Eigen::Vector3d::Zero());
  EXPECT_EQ(windAt(wind, 1.0), Eigen::Vector3d::Zero());  // the ramp starts at 0
  EXPECT_EQ(windAt(wind, 1.125), 0.25 * peak);
  EXPECT_EQ(windAt(wind, 1.25), 0.5 * peak);
  EXPECT_EQ(windAt(wind, 1.375), 0.75 * peak);
  EXPECT_EQ(windAt(wind, 1.5), peak);
  EXPECT_EQ(windAt(wind, 2.0), peak);
  EXPECT_EQ(windAt(wind, 2.5), peak);
  EXPECT_EQ(windAt(wind, 2.625), 0.75 * peak);
  EXPECT_EQ(windAt(wind, 2.875), 0.25 * peak);
  EXPECT_EQ(windAt(wind, 3.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(windAt(wind, 4.0), Eigen::Vector3d::Zero());
}

TEST(GustShape, RampValuesAtMillisecondTicks) {
  // At 1 kHz t = tick * 0.001 is not exact; the values are linear in t to rounding.
  const Eigen::Vector3d peak(0.0, 3.0, 0.0);
  Wind wind(oneGust(0.2, 1.0, 0.1, peak), 7, 1e-3);
  for (int64_t tick = 0; tick <= 1300; ++tick) {
    const double t = tick * 1e-3;
    double shape = 0;
    if (t > 0.2 && t < 0.3) shape = (t - 0.2) / 0.1;
    if (t >= 0.3 && t <= 1.1) shape = 1;
    if (t > 1.1 && t < 1.2) shape = (1.2 - t) / 0.1;
    const Eigen::Vector3d v = wind.velocity(tick, Eigen::Vector3d(0, 0, 5));
    EXPECT_NEAR(v.y(), 3.0 * shape, 1e-11) << tick;
    EXPECT_EQ(v.x(), 0.0);
  }
}

TEST(GustShape, StepGustHoldsPeakOverItsDuration) {
  const Eigen::Vector3d peak(0.0, 0.0, -1.5);
  Wind wind(oneGust(0.5, 0.25, 0.0, peak), 7, kBinaryDt);
  EXPECT_EQ(windAt(wind, 0.5 - kBinaryDt), Eigen::Vector3d::Zero());
  EXPECT_EQ(windAt(wind, 0.5), peak);
  EXPECT_EQ(windAt(wind, 0.625), peak);
  EXPECT_EQ(windAt(wind, 0.75 - kBinaryDt), peak);
  EXPECT_EQ(windAt(wind, 0.75), Eigen::Vector3d::Zero());
  EXPECT_EQ(windAt(wind, 10.0), Eigen::Vector3d::Zero());
}

TEST(GustShape, OverlappingGustsAdd) {
  WindConfig w = oneGust(1.0, 2.0, 0.0, Eigen::Vector3d(1, 0, 0));
  w.gusts.push_back(GustConfig{2.0, 2.0, 1.0, Eigen::Vector3d(0, 2, 0)});
  EXPECT_EQ(gustVelocity_W(w.gusts, 2.5), Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(gustVelocity_W(w.gusts, 3.5), Eigen::Vector3d(0, 1, 0));
}

// Tests of the mean and of turbulence none.

TEST(WindMean, NoTurbulenceGivesExactlyMeanPlusGusts) {
  WindConfig c = oneGust(1.0, 2.0, 0.5, Eigen::Vector3d(4, 0, 0));
  c.mean_mps = Eigen::Vector3d(3.0, -1.0, 0.25);
  Wind wind(c, 7, kBinaryDt);
  EXPECT_EQ(windAt(wind, 0.0), c.mean_mps);
  EXPECT_EQ(windAt(wind, 1.25), Eigen::Vector3d(5.0, -1.0, 0.25));
  EXPECT_EQ(windAt(wind, 2.0), Eigen::Vector3d(7.0, -1.0, 0.25));
  EXPECT_EQ(wind.state().turbulence_W, Eigen::Vector3d::Zero());
  // Position and vehicle velocity change nothing without turbulence.
  const Eigen::Vector3d v =
      wind.velocity(4096, Eigen::Vector3d(100, -20, 300), Eigen::Vector3d(10, 10, -3));
  EXPECT_EQ(v, c.mean_mps);
}

TEST(WindMean, ConstantOverALongRun) {
  WindConfig c;
  c.mean_mps = Eigen::Vector3d(-2.0, 5.0, 0.0);
  Wind wind(c, 1, 1e-3);
  for (int64_t tick = 0; tick < 100000; ++tick) {
    ASSERT_EQ(wind.velocity(tick, Eigen::Vector3d(0, 0, tick * 1e-4)), c.mean_mps);
  }
}

// Tests of the turbulence process.

// A long run at 50 Hz (the discretisation is exact, so the rate does not change the
// statistics), fixed altitude 10 m, mean wind 8 m/s towards north: 20000 s is
// about 2400 correlation times of u (L_u / V = 8.4 s), so the sample std is within ~2%.
struct LongRun {
  double dt_s = 0.02;
  double V_mps = 8.0;
  std::vector<Eigen::Vector3d> turbulence_T;
  std::vector<Eigen::Vector3d> turbulence_W;
};

LongRun runLight() {
  LongRun run;
  WindConfig c;
  c.mean_mps = Eigen::Vector3d(0, run.V_mps, 0);
  c.turbulence.kind = TurbulenceKind::kLight;
  Wind wind(c, 2024, run.dt_s);
  const int64_t n = 1000000;  // 20000 s
  run.turbulence_T.reserve(n);
  run.turbulence_W.reserve(n);
  for (int64_t tick = 0; tick < n; ++tick) {
    wind.velocity(tick, Eigen::Vector3d(3, 4, 10.0));
    run.turbulence_T.push_back(wind.state().turbulence_T);
    run.turbulence_W.push_back(wind.state().turbulence_W);
  }
  return run;
}

Eigen::Vector3d sampleStd(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : x) mean += v;
  mean /= static_cast<double>(x.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& v : x) var += (v - mean).cwiseAbs2();
  return (var / static_cast<double>(x.size() - 1)).cwiseSqrt();
}

// Normalised autocorrelation of component i at a lag of `lag` samples.
double autocorrelation(const std::vector<Eigen::Vector3d>& x, int i, size_t lag) {
  double mean = 0;
  for (const auto& v : x) mean += v[i];
  mean /= static_cast<double>(x.size());
  double c0 = 0, ck = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double a = x[k][i] - mean;
    c0 += a * a;
    if (k + lag < x.size()) ck += a * (x[k + lag][i] - mean);
  }
  return ck / c0;
}

class WindTurbulenceLongRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { run_ = new LongRun(runLight()); }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
  }
  static LongRun* run_;
};
LongRun* WindTurbulenceLongRun::run_ = nullptr;

TEST_F(WindTurbulenceLongRun, SampleStdOfEachComponentIsSigma) {
  TurbulenceConfig t;
  t.kind = TurbulenceKind::kLight;
  const Eigen::Vector3d sigma = drydenParameters(t, 10.0).sigma_mps;
  const Eigen::Vector3d s = sampleStd(run_->turbulence_T);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s[i] / sigma[i], 1.0, 0.10) << "component " << i << ": std " << s[i]
                                            << " sigma " << sigma[i];
  }
  std::cout << "[ measured ] std u v w = " << s.transpose() << " (sigma " << sigma.transpose()
            << ")\n";
}

TEST_F(WindTurbulenceLongRun, ComponentsAreInMeanWindAxes) {
  // Mean wind towards north: u is along +y (north), v along -x (west), w up.
  const Eigen::Vector3d s_T = sampleStd(run_->turbulence_T);
  const Eigen::Vector3d s_W = sampleStd(run_->turbulence_W);
  EXPECT_NEAR(s_W.y(), s_T.x(), 1e-9);
  EXPECT_NEAR(s_W.x(), s_T.y(), 1e-9);
  EXPECT_NEAR(s_W.z(), s_T.z(), 1e-9);
  const Eigen::Vector3d& a = run_->turbulence_T[12345];
  const Eigen::Vector3d& b = run_->turbulence_W[12345];
  EXPECT_NEAR(b.x(), -a.y(), 1e-12);
  EXPECT_NEAR(b.y(), a.x(), 1e-12);
  EXPECT_EQ(b.z(), a.z());
}

TEST_F(WindTurbulenceLongRun, AutocorrelationAtOneScaleLength) {
  // u: first order, exp(-V tau / L_u) = exp(-1) at tau = L_u / V. v and w: the transverse
  // form (1 - xi / 2L) exp(-xi / L) = exp(-1) / 2 at xi = L. Lags rounded to whole samples,
  // the expected values at the rounded lag.
  const Eigen::Vector3d L = drydenLowAltitude(drydenW20_mps(TurbulenceKind::kLight), 10.0).length_m;
  for (int i = 0; i < 3; ++i) {
    const size_t lag = static_cast<size_t>(std::llround(L[i] / run_->V_mps / run_->dt_s));
    const double x = static_cast<double>(lag) * run_->dt_s * run_->V_mps / L[i];
    const double want = i == 0 ? std::exp(-x) : (1 - x / 2) * std::exp(-x);
    const double got = autocorrelation(run_->turbulence_T, i, lag);
    EXPECT_NEAR(got, want, 0.03) << "component " << i << " lag " << lag;
    std::cout << "[ measured ] component " << i << " lag " << lag << " samples: r = " << got
              << " (closed form " << want << ")\n";
  }
}

TEST(WindTurbulence, SameSeedSameSequenceOtherSeedDifferent) {
  WindConfig c;
  c.mean_mps = Eigen::Vector3d(5, 0, 0);
  c.turbulence.kind = TurbulenceKind::kModerate;
  Wind a(c, 42, 1e-3), b(c, 42, 1e-3), other(c, 43, 1e-3);
  int differing = 0;
  for (int64_t tick = 0; tick < 5000; ++tick) {
    const Eigen::Vector3d p(0, 0, 1 + tick * 1e-3);
    const Eigen::Vector3d va = a.velocity(tick, p);
    ASSERT_EQ(va, b.velocity(tick, p)) << tick;  // bitwise
    if (va != other.velocity(tick, p)) ++differing;
  }
  EXPECT_EQ(differing, 5000);
  EXPECT_NE(windTurbulenceSeed(42), windTurbulenceSeed(43));
}

TEST(WindTurbulence, RepeatedTickIsCachedSkippedTicksStillStep) {
  WindConfig c;
  c.mean_mps = Eigen::Vector3d(5, 0, 0);
  c.turbulence.kind = TurbulenceKind::kSevere;
  const Eigen::Vector3d p(0, 0, 20);
  Wind every(c, 9, 1e-3), sparse(c, 9, 1e-3);
  Eigen::Vector3d at_100;
  for (int64_t tick = 0; tick <= 100; ++tick) at_100 = every.velocity(tick, p);
  sparse.velocity(0, p);
  EXPECT_EQ(sparse.velocity(100, p), at_100);
  EXPECT_EQ(sparse.velocity(100, p), at_100);  // same tick: the same value, no step
  EXPECT_EQ(every.velocity(101, p), sparse.velocity(101, p));
  EXPECT_THROW(sparse.velocity(50, p), std::logic_error);
}

TEST(WindTurbulence, ZeroMeanWindPutsUAlongEast) {
  EXPECT_EQ(meanWindAxes_R_WT(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  EXPECT_EQ(meanWindAxes_R_WT(Eigen::Vector3d(0, 0, 3)), Eigen::Matrix3d::Identity());
  WindConfig c;
  c.turbulence.kind = TurbulenceKind::kLight;
  Wind wind(c, 3, 1e-3);
  for (int64_t tick = 0; tick < 10; ++tick) {
    wind.velocity(tick, Eigen::Vector3d(0, 0, 10));
    EXPECT_EQ(wind.state().turbulence_W, wind.state().turbulence_T);
    EXPECT_EQ(wind.state().airspeed_mps, 1.0);  // |mean| = 0, floored at 1 m/s
  }
}

TEST(WindTurbulence, AirspeedIsRelativeToTheMeanWindAndFloored) {
  WindConfig c;
  c.mean_mps = Eigen::Vector3d(3, 4, 0);
  c.turbulence.kind = TurbulenceKind::kLight;
  Wind wind(c, 3, 1e-3);
  wind.velocity(0, Eigen::Vector3d(0, 0, -1));
  EXPECT_DOUBLE_EQ(wind.state().airspeed_mps, 5.0);
  EXPECT_DOUBLE_EQ(wind.state().altitude_m, 10 * kFoot_m);  // clamped from -1 m
  wind.velocity(1, Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(3, 4, 0));  // moving with the air
  EXPECT_DOUBLE_EQ(wind.state().airspeed_mps, 1.0);
  wind.velocity(2, Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(-3, -4, 0));
  EXPECT_DOUBLE_EQ(wind.state().airspeed_mps, 10.0);
}

// Tests of validation.

std::string problemOf(const WindConfig& c) {
  const auto p = findWindConfigProblem(c);
  if (!p) return "";
  std::string out = p->key;
  out.append(": ").append(p->problem);
  return out;
}

TEST(WindConfigCheck, EachRuleNamesTheField) {
  EXPECT_EQ(problemOf(WindConfig{}), "");
  WindConfig c;
  c.mean_mps.x() = std::nan("");
  EXPECT_EQ(problemOf(c), "mean_mps: must be finite");
  EXPECT_EQ(problemOf(oneGust(-1, 2, 0, Eigen::Vector3d::Zero())),
            "gusts[0].start_s: expected a finite value >= 0, got -1");
  EXPECT_EQ(problemOf(oneGust(1, 0, 0, Eigen::Vector3d::Zero())),
            "gusts[0].duration_s: expected a finite value > 0, got 0");
  EXPECT_EQ(problemOf(oneGust(1, 2, -0.5, Eigen::Vector3d::Zero())),
            "gusts[0].ramp_s: expected a finite value >= 0, got -0.5");
  WindConfig two = oneGust(1, 2, 0.5, Eigen::Vector3d::Zero());
  two.gusts.push_back(GustConfig{0, 5, 3, Eigen::Vector3d::Zero()});
  EXPECT_EQ(problemOf(two), "gusts[1].ramp_s: 2 x ramp_s (6) exceeds duration_s (5)");
  EXPECT_EQ(problemOf(oneGust(1, 2, 0, Eigen::Vector3d(0, INFINITY, 0))),
            "gusts[0].peak_mps: must be finite");

  WindConfig t;
  t.turbulence.min_airspeed_mps = 0;
  EXPECT_EQ(problemOf(t), "turbulence.min_airspeed_mps: expected a finite value > 0, got 0");
  t.turbulence.min_airspeed_mps = 1;
  t.turbulence.kind = TurbulenceKind::kExplicit;
  t.turbulence.sigma_v_mps = -0.1;
  EXPECT_EQ(problemOf(t), "turbulence.sigma_v_mps: expected a finite value >= 0, got -0.1");
  t.turbulence.sigma_v_mps = 0.1;
  t.turbulence.length_w_m = 0.0;
  EXPECT_EQ(problemOf(t), "turbulence.length_w_m: expected a finite value > 0, got 0");
}

TEST(WindConfigCheck, ConstructorThrowsWithTheKey) {
  try {
    Wind wind(oneGust(1, 2, 1.5, Eigen::Vector3d::Zero()), 1, 1e-3);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "wind.gusts[0].ramp_s: 2 x ramp_s (3) exceeds duration_s (2)");
  }
  EXPECT_THROW(Wind(WindConfig{}, 1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim
