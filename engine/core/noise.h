// Seeded noise for the sensor models (DESIGN.md §2, §4; STYLE.md 7): one generator per
// component, seeded from the scenario seed and the component's own name, and the three
// error terms every sensor uses — white noise from a continuous density, a bias random walk
// (optionally first-order correlated), and a turn-on bias drawn once.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/core/mersenne_twister.h"

namespace quadsim {

/// FNV-1a, 64 bit, of the bytes of `text`: a stable hash (same on every machine and build).
uint64_t fnv1a64(std::string_view text);

/// One step of SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
uint64_t splitmix64(uint64_t x);

/// Seed of component `name` in a run with `scenario_seed`: splitmix64(seed ^ fnv1a64(name)).
uint64_t componentSeed(uint64_t scenario_seed, std::string_view name);

/// A component's own random stream. Normal deviates come from a ziggurat (noise.cc) over
/// the 64-bit Mersenne Twister (MersenneTwister64: std::mt19937_64's output, which the
/// standard fixes, with a faster refill), not from std::normal_distribution (whose algorithm
/// is left to the library), so a stream is the same with any standard library.
class NoiseSource {
 public:
  NoiseSource(uint64_t scenario_seed, std::string name);

  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal N(0, 1). The ziggurat's common case (a draw inside its layer's
  /// rectangle: 97 % of the demo's draws) is inline here; the rest is normalSlow() in
  /// noise.cc.
  double normal() {
    const uint64_t bits = engine_();
    const int i = static_cast<int>(bits & (kZigLayers - 1));             // bits 0..6
    const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;  // bits 11..63
    const double x = u * zig_->x[i];
    if (std::abs(x) < zig_->x[i + 1]) return x;
    return normalSlow(i, u, x);
  }
  /// N(0, sigma^2); 0 when sigma is 0 (a draw is still consumed, so a stream's position
  /// does not depend on which figures are zero).
  double gaussian(double sigma) { return sigma * normal(); }
  /// Three independent N(0, sigma_i^2).
  Eigen::Vector3d gaussian3(const Eigen::Vector3d& sigma);

  const std::string& name() const { return name_; }
  uint64_t seed() const { return seed_; }

 private:
  static constexpr int kZigLayers = 128;
  struct ZigguratTables {
    double x[kZigLayers + 1];  // x[0] = V / f(R) (base width), x[1] = R, ..., x[128] = 0
    double f[kZigLayers + 1];  // f(x[i])
  };
  static const ZigguratTables& zigguratTables();
  /// The draw (layer i, u, x = u x[i]) fell outside its rectangle: the tail or the wedge,
  /// then further draws until one is accepted.
  double normalSlow(int i, double u, double x);

  std::string name_;
  uint64_t seed_;
  MersenneTwister64 engine_;
  const ZigguratTables* zig_;  // built once per process, read on every draw
};

/// Error figures of one sensor axis, in the unit u of the signal (rad/s for a gyro, m/s^2
/// for an accelerometer, gauss, Pa, m, ...). All zero means a perfect axis.
struct AxisNoiseConfig {
  double density_per_rthz = 0;      // white noise density [u/sqrt(Hz)]; sigma = d / sqrt(dt)
  double random_walk_per_s_rthz = 0;  // bias random walk [u/s/sqrt(Hz)]
  double correlation_time_s = 0;    // bias correlation time; 0 = pure random walk
  double turn_on_sigma = 0;         // turn-on bias, drawn once [u]
};

/// The same figures on three axes (x, y, z of the sensor's frame).
struct NoiseConfig3 {
  AxisNoiseConfig x, y, z;
  /// The same figures on all three axes.
  static NoiseConfig3 uniform(AxisNoiseConfig axis) {
    NoiseConfig3 c;
    c.x = c.y = c.z = axis;
    return c;
  }
  const AxisNoiseConfig& axis(int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

/// Discrete white-noise sigma for sample period dt: density / sqrt(dt)
/// (shared/reference/sensors.md, first paragraph).
double whiteSigma(double density_per_rthz, double dt_s);

/// One step of the bias process over dt with drive w ~ N(0, 1).
/// Without correlation (tau = 0): b += rw sqrt(dt) w, i.e. N(0, (rw sqrt(dt))^2) per
/// sample as shared/reference/sensors.md states, so Var b(t) = rw^2 t.
/// With correlation time tau: the exact discretisation of the Gauss-Markov process
/// db = -b/tau dt + rw dW, i.e. b = phi b + rw sqrt(tau/2 (1 - phi^2)) w with
/// phi = exp(-dt/tau); it tends to rw sqrt(dt) w for dt << tau and its stationary sigma is
/// rw sqrt(tau/2).
double biasStep(double bias, double random_walk_per_s_rthz, double correlation_time_s,
                double dt_s, double w);

/// State of a three-axis error process: the bias (turn-on + random walk) carried between
/// samples.
struct NoiseState3 {
  Eigen::Vector3d turn_on_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d walk_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias() const { return turn_on_bias + walk_bias; }
};

/// The error of a three-axis sensor sampled every dt: owns its NoiseSource and its state.
/// Order of draws (fixed, so streams are reproducible): at construction the three turn-on
/// biases x, y, z; at each sample the three bias drives, then the three white deviates.
class NoiseProcess3 {
 public:
  NoiseProcess3(const NoiseConfig3& config, double dt_s, uint64_t scenario_seed,
                std::string name);

  /// Advances the bias by one sample period and returns truth + bias + white noise.
  Eigen::Vector3d corrupt(const Eigen::Vector3d& truth);

  const NoiseState3& state() const { return state_; }
  const NoiseConfig3& config() const { return config_; }
  const NoiseSource& source() const { return source_; }

 private:
  NoiseConfig3 config_;
  double dt_s_;
  NoiseSource source_;
  NoiseState3 state_;
  // Per axis, fixed for a run (computed once: exp/expm1 per sample was a measurable cost).
  double walk_phi_[3] = {1, 1, 1};  // bias decay per sample (1: pure random walk)
  double walk_sigma_[3] = {0, 0, 0};  // bias increment sigma per sample
  double white_sigma_[3] = {0, 0, 0};
};

/// Single-axis version (barometer): same order of draws with one axis.
class NoiseProcess1 {
 public:
  NoiseProcess1(const AxisNoiseConfig& config, double dt_s, uint64_t scenario_seed,
                std::string name);

  /// Advances the bias and returns truth + bias + white noise.
  double corrupt(double truth);

  double bias() const { return turn_on_bias_ + walk_bias_; }
  const AxisNoiseConfig& config() const { return config_; }

 private:
  AxisNoiseConfig config_;
  double dt_s_;
  NoiseSource source_;
  double turn_on_bias_ = 0;
  double walk_bias_ = 0;
};

}  // namespace quadsim
