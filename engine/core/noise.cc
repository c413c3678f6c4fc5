#include "engine/core/noise.h"

#include <cmath>
#include <utility>

#include "engine/core/errors.h"

namespace quadsim {

uint64_t fnv1a64(std::string_view text) {
  // FNV-1a parameters from the FNV reference (Fowler, Noll, Vo; IETF draft-eastlake-fnv).
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

uint64_t componentSeed(uint64_t scenario_seed, std::string_view name) {
  return splitmix64(scenario_seed ^ fnv1a64(name));
}

NoiseSource::NoiseSource(uint64_t scenario_seed, std::string name)
    : name_(std::move(name)),
      seed_(componentSeed(scenario_seed, name_)),
      engine_(seed_),
      zig_(&zigguratTables()) {}

double NoiseSource::uniform() {
  // Top 53 bits -> [0, 1) with every value a multiple of 2^-53.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

// Ziggurat for the standard normal (Marsaglia and Tsang, "The Ziggurat Method for Generating
// Random Variables", J. Stat. Softw. 5(8), 2000), 128 layers of equal area V under
// f(x) = exp(-x^2 / 2); R is where the base layer's tail begins. The base layer's uniform
// and its index come from disjoint bits of one draw, and the wedge and tail tests use fresh
// uniforms, as in Doornik, "An Improved Ziggurat Method to Generate Normal Random Samples"
// (2005), which removes the correlation of the original's shared bits. The first test of
// each draw (inside the rectangle) is NoiseSource::normal() in noise.h.
namespace {
constexpr double kZigR = 3.442619855899;
constexpr double kZigV = 9.91256303526217e-3;
}  // namespace

const NoiseSource::ZigguratTables& NoiseSource::zigguratTables() {
  static const ZigguratTables t = [] {
    ZigguratTables z{};
    const auto f = [](double x) { return std::exp(-0.5 * x * x); };
    z.x[0] = kZigV / f(kZigR);
    z.x[1] = kZigR;
    for (int i = 1; i < kZigLayers - 1; ++i)
      z.x[i + 1] = std::sqrt(-2 * std::log(kZigV / z.x[i] + f(z.x[i])));
    z.x[kZigLayers] = 0;
    for (int i = 0; i <= kZigLayers; ++i) z.f[i] = f(z.x[i]);
    return z;
  }();
  return t;
}

double NoiseSource::normalSlow(int i, double u, double x) {
  const ZigguratTables& z = *zig_;
  for (;;) {
    if (i == 0) {
      // The tail beyond R, by Marsaglia's exponential rejection.
      double a, b;
      do {
        a = -std::log(1.0 - uniform()) / kZigR;
        b = -std::log(1.0 - uniform());
      } while (2 * b < a * a);
      return u < 0 ? -(kZigR + a) : kZigR + a;
    }
    // The wedge between this layer's rectangle and the curve.
    if (z.f[i] + uniform() * (z.f[i + 1] - z.f[i]) < std::exp(-0.5 * x * x)) return x;
    // Rejected: a fresh draw, its rectangle test first.
    const uint64_t bits = engine_();
    i = static_cast<int>(bits & (kZigLayers - 1));
    u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
    x = u * z.x[i];
    if (std::abs(x) < z.x[i + 1]) return x;
  }
}

Eigen::Vector3d NoiseSource::gaussian3(const Eigen::Vector3d& sigma) {
  const double x = gaussian(sigma.x());
  const double y = gaussian(sigma.y());
  const double z = gaussian(sigma.z());
  return {x, y, z};
}

double whiteSigma(double density_per_rthz, double dt_s) {
  QUADSIM_DEMAND(dt_s > 0);
  return density_per_rthz / std::sqrt(dt_s);
}

double biasStep(double bias, double random_walk_per_s_rthz, double correlation_time_s,
                double dt_s, double w) {
  if (correlation_time_s <= 0) return bias + random_walk_per_s_rthz * std::sqrt(dt_s) * w;
  const double phi = std::exp(-dt_s / correlation_time_s);
  // 1 - phi^2 = -expm1(-2 dt / tau), accurate when dt << tau.
  const double one_minus_phi2 = -std::expm1(-2 * dt_s / correlation_time_s);
  const double sigma = random_walk_per_s_rthz * std::sqrt(0.5 * correlation_time_s * one_minus_phi2);
  return phi * bias + sigma * w;
}

namespace {
void checkAxis(const AxisNoiseConfig& c) {
  QUADSIM_DEMAND(c.density_per_rthz >= 0 && c.random_walk_per_s_rthz >= 0 &&
                 c.correlation_time_s >= 0 && c.turn_on_sigma >= 0);
}
}  // namespace

NoiseProcess3::NoiseProcess3(const NoiseConfig3& config, double dt_s, uint64_t scenario_seed,
                             std::string name)
    : config_(config), dt_s_(dt_s), source_(scenario_seed, std::move(name)) {
  QUADSIM_DEMAND(dt_s > 0);
  for (int i = 0; i < 3; ++i) {
    const AxisNoiseConfig& a = config_.axis(i);
    checkAxis(a);
    state_.turn_on_bias[i] = source_.gaussian(a.turn_on_sigma);
    // The same numbers biasStep() computes, once: a bias step is phi b + sigma w.
    if (a.correlation_time_s <= 0) {
      walk_sigma_[i] = a.random_walk_per_s_rthz * std::sqrt(dt_s_);
    } else {
      walk_phi_[i] = std::exp(-dt_s_ / a.correlation_time_s);
      const double one_minus_phi2 = -std::expm1(-2 * dt_s_ / a.correlation_time_s);
      walk_sigma_[i] = a.random_walk_per_s_rthz * std::sqrt(0.5 * a.correlation_time_s * one_minus_phi2);
    }
    white_sigma_[i] = whiteSigma(a.density_per_rthz, dt_s_);
  }
}

Eigen::Vector3d NoiseProcess3::corrupt(const Eigen::Vector3d& truth) {
  for (int i = 0; i < 3; ++i) {
    const double w = source_.normal();
    const double b = state_.walk_bias[i];
    state_.walk_bias[i] = walk_phi_[i] == 1 ? b + walk_sigma_[i] * w : walk_phi_[i] * b + walk_sigma_[i] * w;
  }
  Eigen::Vector3d out = truth + state_.bias();
  for (int i = 0; i < 3; ++i) out[i] += source_.gaussian(white_sigma_[i]);
  return out;
}

NoiseProcess1::NoiseProcess1(const AxisNoiseConfig& config, double dt_s,
                             uint64_t scenario_seed, std::string name)
    : config_(config), dt_s_(dt_s), source_(scenario_seed, std::move(name)) {
  QUADSIM_DEMAND(dt_s > 0);
  checkAxis(config_);
  turn_on_bias_ = source_.gaussian(config_.turn_on_sigma);
}

double NoiseProcess1::corrupt(double truth) {
  walk_bias_ = biasStep(walk_bias_, config_.random_walk_per_s_rthz, config_.correlation_time_s,
                        dt_s_, source_.normal());
  return truth + bias() + source_.gaussian(whiteSigma(config_.density_per_rthz, dt_s_));
}

}  // namespace quadsim
