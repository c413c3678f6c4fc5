// quadsim-fc's rejections said as they happen, rate-limited: the first at once, then at most
// a line a second with how many came since, the rest at the end. A peer that speaks another
// protocol is seen at its first message, and a flood of bad ones does not flood stderr.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace quadsim {

class RejectionReport {
 public:
  /// The line to print, if any, given `total` rejections so far, the last one's reason and
  /// the time `now_s` (seconds on any steady clock); `at_end` says whatever is left.
  std::optional<std::string> update(uint64_t total, const std::string& last, double now_s, bool at_end) {
    if (total == reported_) return std::nullopt;
    if (reported_ > 0 && !at_end && now_s - last_s_ < kPeriod_s) return std::nullopt;
    std::string line = "quadsim-fc: " + std::to_string(total - reported_) + " message(s) rejected (" +
                       std::to_string(total) + " in all), the last: " + last;
    reported_ = total;
    last_s_ = now_s;
    return line;
  }

  static constexpr double kPeriod_s = 1.0;

 private:
  uint64_t reported_ = 0;
  double last_s_ = 0;
};

}  // namespace quadsim
