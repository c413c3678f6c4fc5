#include "app/progress.h"

#include <unistd.h>

#include <cstdio>

namespace quadsim {

ProgressLine::ProgressLine(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(double done, double total, const char* unit) {
  if (!enabled_ || (calls_++ & 4095u) != 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200))
    return;
  last_ = now;
  shown_ = true;
  const double pct = total > 0 ? 100.0 * done / total : 0.0;
  std::fprintf(stderr, "\r%s %5.1f%%  %.1f / %.1f %s ", label_.c_str(), pct, done, total,
               unit);
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

}  // namespace quadsim
