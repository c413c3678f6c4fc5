// Seeded noise (engine/noise.h): stable seeds, reproducible and independent streams, and
// the white-noise, random-walk, Gauss-Markov and turn-on-bias statistics against their
// closed forms (shared/reference/sensors.md, first paragraph).
#include "engine/core/noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace quadsim {
namespace {

// Sample mean and standard deviation.
struct Stats {
  double mean = 0;
  double std = 0;
};
Stats stats(const std::vector<double>& x) {
  double s = 0, ss = 0;
  for (double v : x) s += v;
  const double m = s / static_cast<double>(x.size());
  for (double v : x) ss += (v - m) * (v - m);
  return {m, std::sqrt(ss / static_cast<double>(x.size() - 1))};
}

TEST(NoiseSeed, HashesAreStable) {
  // FNV-1a 64 test vectors (empty string is the offset basis).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  // SplitMix64 of 0: first output of the reference generator seeded with 0.
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(componentSeed(7, "imu.gyro"), splitmix64(7 ^ fnv1a64("imu.gyro")));
}

TEST(MersenneTwister64, IsStdMt19937_64OutputForOutput) {
  // The standard's own check of the engine ([rand.predef]): the 10000th output of a
  // default-constructed mt19937_64 is 9981545732273789042.
  MersenneTwister64 d;
  for (int i = 1; i < 10000; ++i) d();
  EXPECT_EQ(d(), 9981545732273789042ULL);
  // And the library's engine, draw for draw, over several refills, for seeds of the kind
  // componentSeed gives (full 64-bit) and small ones.
  for (const uint64_t seed : {uint64_t{0}, uint64_t{1}, uint64_t{5489}, componentSeed(42, "imu.gyro"),
                              ~uint64_t{0}}) {
    MersenneTwister64 ours(seed);
    std::mt19937_64 reference(seed);
    for (int i = 0; i < 3000; ++i) ASSERT_EQ(ours(), reference()) << "seed " << seed << ", draw " << i;
  }
}

TEST(NoiseSource, SameSeedAndNameGiveTheSameStream) {
  NoiseSource a(42, "imu.gyro"), b(42, "imu.gyro");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal()) << "draw " << i;
}

TEST(NoiseSource, DifferentNamesOrSeedsGiveDifferentStreams) {
  NoiseSource a(42, "imu.gyro"), b(42, "imu.accel"), c(43, "imu.gyro");
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal();
    same_ab += x == b.normal();
    same_ac += x == c.normal();
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(NoiseSource, NormalHasUnitVariance) {
  NoiseSource s(1, "normal");
  std::vector<double> x(200000);
  for (double& v : x) v = s.normal();
  const Stats st = stats(x);
  // Standard errors: mean 1/sqrt(N) = 2.2e-3, std 1/sqrt(2N) = 1.6e-3.
  EXPECT_NEAR(st.mean, 0, 0.01);
  EXPECT_NEAR(st.std, 1, 0.01);
}

TEST(NoiseSource, NormalFollowsTheGaussianCdfIntoTheTails) {
  // GIVEN 10^6 draws, WHEN counted below points of the body, the ziggurat's layer edges
  // (0.2, 3.44 = where its tail starts) and deep in the tail
  NoiseSource s(3, "cdf");
  constexpr int kN = 1000000;
  const std::vector<double> points = {-4.0, -3.442619855899, -2.5, -1.0, -0.2, 0.0,
                                      0.2,  0.7,             1.5,  3.0,  3.442619855899, 4.0};
  std::vector<int> below(points.size(), 0);
  double m3 = 0, m4 = 0;
  for (int k = 0; k < kN; ++k) {
    const double x = s.normal();
    m3 += x * x * x;
    m4 += x * x * x * x;
    for (size_t j = 0; j < points.size(); ++j) below[j] += x < points[j];
  }
  // THEN each fraction is the normal CDF within 5 binomial standard errors
  for (size_t j = 0; j < points.size(); ++j) {
    const double phi = 0.5 * std::erfc(-points[j] / std::sqrt(2.0));
    const double se = std::sqrt(phi * (1 - phi) / kN);
    EXPECT_NEAR(static_cast<double>(below[j]) / kN, phi, 5 * se + 1e-7) << "at " << points[j];
  }
  // and third moment 0, fourth moment 3 (standard errors sqrt(6/N), sqrt(96/N))
  EXPECT_NEAR(m3 / kN, 0.0, 5 * std::sqrt(6.0 / kN));
  EXPECT_NEAR(m4 / kN, 3.0, 5 * std::sqrt(96.0 / kN));
}

TEST(NoiseWhite, SampleStdIsDensityOverRootDt) {
  // GIVEN the ADIS16448 gyro density at 1 kHz: sigma = 3.3948e-4 / sqrt(1e-3) = 1.0735e-2
  AxisNoiseConfig a;
  a.density_per_rthz = 3.3948e-4;
  const double dt = 1e-3;
  NoiseProcess3 p(NoiseConfig3::uniform(a), dt, 3, "white");
  std::vector<double> x(100000);
  for (double& v : x) v = p.corrupt(Eigen::Vector3d::Zero()).y();
  const Stats st = stats(x);
  const double want = a.density_per_rthz / std::sqrt(dt);
  // Measured: ratio 0.9999.
  EXPECT_NEAR(st.std / want, 1, 0.02);
  EXPECT_NEAR(st.mean, 0, 4 * want / std::sqrt(100000.0));
}

// Variance across `runs` independent streams of the bias after `steps` samples of dt.
double biasVarianceAfter(const AxisNoiseConfig& a, double dt, int steps, int runs) {
  std::vector<double> b(static_cast<size_t>(runs));
  for (int r = 0; r < runs; ++r) {
    NoiseProcess1 p(a, dt, 11, std::string("walk/").append(std::to_string(r)));
    for (int k = 0; k < steps; ++k) p.corrupt(0);
    b[static_cast<size_t>(r)] = p.bias();
  }
  const Stats st = stats(b);
  return st.std * st.std;
}

TEST(NoiseRandomWalk, VarianceGrowsLikeRwSquaredTimesT) {
  // GIVEN a pure random walk (no correlation), rw = 6e-3 (ADIS16448 accel), dt = 1 ms
  AxisNoiseConfig a;
  a.random_walk_per_s_rthz = 6.0e-3;
  // THEN Var b(t) = rw^2 t at t = 0.5 s and 2 s (2000 runs: standard error of a
  // variance ~ sqrt(2/2000) = 3 %). Measured ratios 1.0075 and 1.0086.
  for (const int steps : {500, 2000}) {
    const double t = steps * 1e-3;
    const double var = biasVarianceAfter(a, 1e-3, steps, 2000);
    EXPECT_NEAR(var / (a.random_walk_per_s_rthz * a.random_walk_per_s_rthz * t), 1, 0.12)
        << "t = " << t;
  }
}

TEST(NoiseRandomWalk, CorrelatedBiasFollowsGaussMarkovVariance) {
  // GIVEN rw = 2, tau = 1 s, dt = 10 ms
  // THEN Var b(t) = rw^2 tau / 2 (1 - exp(-2 t / tau)): 0.8647 at 1 s, 1.9987 at 4 s
  // (stationary rw^2 tau / 2 = 2), well below the uncorrelated rw^2 t. Measured ratios
  // 1.011 and 1.017.
  AxisNoiseConfig a;
  a.random_walk_per_s_rthz = 2.0;
  a.correlation_time_s = 1.0;
  for (const double t : {1.0, 4.0}) {
    const double want = 4.0 * 1.0 / 2 * (1 - std::exp(-2 * t));
    const double var = biasVarianceAfter(a, 0.01, static_cast<int>(std::lround(t / 0.01)), 2000);
    EXPECT_NEAR(var / want, 1, 0.12) << "t = " << t;
  }
}

TEST(NoiseRandomWalk, SmallStepMatchesUncorrelatedStep) {
  // For dt << tau the Gauss-Markov step is phi b + rw sqrt(dt) w to first order.
  const double b = biasStep(0.3, 2.0, 1e6, 1e-3, 0.7);
  EXPECT_NEAR(b, 0.3 + 2.0 * std::sqrt(1e-3) * 0.7, 1e-9);
}

TEST(NoiseTurnOn, BiasIsDrawnOnceAndHasItsSigma) {
  AxisNoiseConfig a;
  a.turn_on_sigma = 0.196;
  // Constant over samples of one stream.
  NoiseProcess3 p(NoiseConfig3::uniform(a), 1e-3, 5, "turn_on");
  const Eigen::Vector3d first = p.corrupt(Eigen::Vector3d::Zero());
  for (int k = 0; k < 100; ++k) ASSERT_EQ(p.corrupt(Eigen::Vector3d::Zero()), first);
  EXPECT_EQ(first, p.state().turn_on_bias);
  // Across 4000 streams its std is turn_on_sigma (standard error 1.1 %).
  std::vector<double> x;
  for (int r = 0; r < 4000; ++r) {
    NoiseProcess1 q(a, 1e-3, 5, std::string("turn_on/").append(std::to_string(r)));
    x.push_back(q.bias());
  }
  EXPECT_NEAR(stats(x).std / a.turn_on_sigma, 1, 0.05);
}

}  // namespace
}  // namespace quadsim
