// "Is this tick a multiple of the period?" without a division on every tick. Sensors,
// controllers, log rows and wind each ask once per physics tick. A 64-bit division costs
// tens of cycles, and a tick asked nine of them. This keeps the next multiple instead, and
// divides only when the ticks jump past it (or go back).
#pragma once

#include <cstdint>

namespace quadsim {

class TickPeriod {
 public:
  /// period >= 1 (the callers' sample periods, already validated).
  explicit TickPeriod(int64_t period) : period_(period), next_(0) {}

  /// tick % period == 0, for any sequence of ticks below INT64_MAX - period (a tick count:
  /// 2.9 million years at 100 kHz).
  bool due(int64_t tick) {
    if (tick == next_) {
      next_ += period_;
      return true;
    }
    // Strictly between two consecutive multiples: not one.
    if (tick < next_ && tick > next_ - period_) return false;
    const int64_t r = tick % period_;
    next_ = tick - r + period_;  // tick - r is a multiple (truncated towards zero)
    return r == 0;
  }

  int64_t period() const { return period_; }

 private:
  int64_t period_;
  int64_t next_;  // a multiple of period_
};

}  // namespace quadsim
