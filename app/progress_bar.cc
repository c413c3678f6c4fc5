#include "app/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace quadsim {

namespace {
constexpr size_t kBarWidth = 30;

// `done` of `total` as a bar of '#' and '.'.
std::string barText(size_t done, size_t total) {
  const size_t filled = total > 0 ? kBarWidth * std::min(done, total) / total : kBarWidth;
  std::string bar(filled, '#');
  return bar.append(kBarWidth - filled, '.');
}
}  // namespace

ProgressBar::ProgressBar(std::string label, size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(size_t done, size_t failed, size_t running) {
  if (!enabled_) return;
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu cases, %zu not passing, %zu running, %.0f s",
               label_.c_str(), barText(done, total_).c_str(), done, total_, failed, running, elapsed_s);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressBar::update(size_t done, const char* unit) {
  if (!enabled_) return;
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu %s, %.0f s", label_.c_str(), barText(done, total_).c_str(), done,
               total_, unit, elapsed_s);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressBar::finish() {
  if (shown_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  shown_ = false;
}

}  // namespace quadsim
