// A progress bar for many jobs on a terminal: cases done / total, failures so far and
// elapsed time (`quadsim campaign`), or items done / total (`quadsim render`'s frames).
// Silent when stderr is not a TTY.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace quadsim {

class ProgressBar {
 public:
  /// `enabled` is ANDed with "stderr is a terminal".
  ProgressBar(std::string label, size_t total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Redraws the bar: `done` finished jobs, `failed` of them not passing, `running` now.
  void update(size_t done, size_t failed, size_t running);
  /// Redraws the bar for items that cannot fail: "12/40 frames, 3 s" for unit "frames".
  void update(size_t done, const char* unit);
  /// Clears the bar.
  void finish();

 private:
  std::string label_;
  size_t total_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace quadsim
