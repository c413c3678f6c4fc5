#include "app/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace quadsim {

namespace {
constexpr size_t kBarWidth = 30;
}  // namespace

ProgressBar::ProgressBar(std::string label, size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(size_t done, size_t failed, size_t running) {
  if (!enabled_) return;
  const size_t filled = total_ > 0 ? kBarWidth * done / total_ : kBarWidth;
  std::string bar(filled, '#');
  bar.append(kBarWidth - filled, '.');
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu cases, %zu not passing, %zu running, %.0f s",
               label_.c_str(), bar.c_str(), done, total_, failed, running, elapsed_s);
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
