// The 64-bit Mersenne Twister, output for output the same as std::mt19937_64 (the C++
// standard fixes that engine's algorithm and parameters, [rand.eng.mers] and
// [rand.predef]; Matsumoto and Nishimura, ACM TOMACS 8(1), 1998; Nishimura, ACM TOMACS
// 10(4), 2000, for the 64-bit parameters), with a branch-free refill.
//
// Why not std::mt19937_64 itself: libstdc++'s refill picks the twist constant with a branch
// on the low bit of each word, a coin flip the CPU mispredicts half the time. In the demo's
// profile that refill took 3.4 % of the run's time (1.4 % of its instructions). Here the
// constant is masked in instead. tests/engine/noise_test.cc checks the output against
// std::mt19937_64 and the standard's 10000th-output value.
#pragma once

#include <cstddef>
#include <cstdint>

namespace quadsim {

class MersenneTwister64 {
 public:
  using result_type = uint64_t;

  explicit MersenneTwister64(uint64_t seed = 5489u) {
    x_[0] = seed;
    for (size_t i = 1; i < kN; ++i) x_[i] = kF * (x_[i - 1] ^ (x_[i - 1] >> 62)) + i;
    next_ = kN;
  }

  uint64_t operator()() {
    if (next_ >= kN) refill();
    uint64_t z = x_[next_++];
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    z ^= z >> 43;
    return z;
  }

  static constexpr uint64_t min() { return 0; }
  static constexpr uint64_t max() { return ~0ULL; }

 private:
  static constexpr size_t kN = 312;
  static constexpr size_t kM = 156;
  static constexpr uint64_t kA = 0xb5026f5aa96619e9ULL;
  static constexpr uint64_t kF = 6364136223846793005ULL;
  static constexpr uint64_t kUpper = ~0ULL << 31;  // the top w - r = 33 bits
  static constexpr uint64_t kLower = ~kUpper;

  // Word k from the top of x_[k] and the rest of x_[k + 1], twisted into x_[k + m].
  static uint64_t twist(uint64_t k_word, uint64_t next_word, uint64_t m_word) {
    const uint64_t y = (k_word & kUpper) | (next_word & kLower);
    return m_word ^ (y >> 1) ^ ((0 - (y & 1)) & kA);
  }

  void refill() {
    size_t k = 0;
    for (; k < kN - kM; ++k) x_[k] = twist(x_[k], x_[k + 1], x_[k + kM]);
    for (; k < kN - 1; ++k) x_[k] = twist(x_[k], x_[k + 1], x_[k + kM - kN]);
    x_[kN - 1] = twist(x_[kN - 1], x_[0], x_[kM - 1]);
    next_ = 0;
  }

  uint64_t x_[kN];
  size_t next_;
};

}  // namespace quadsim
