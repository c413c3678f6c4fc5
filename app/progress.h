// A single updating progress line on a terminal; silent when stderr is not a TTY.
#pragma once

#include <chrono>
#include <string>

namespace quadsim {

class ProgressLine {
 public:
  /// `enabled` is ANDed with "stderr is a terminal". Nothing shows for the first second.
  ProgressLine(std::string label, bool enabled);
  ~ProgressLine();
  /// Cheap to call often: looks at the clock only every 4096 calls.
  void update(double done, double total, const char* unit);
  /// Clears the line.
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool shown_ = false;
  unsigned calls_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace quadsim
