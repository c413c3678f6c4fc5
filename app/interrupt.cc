#include "app/interrupt.h"

#include <csignal>

namespace quadsim {
namespace {

std::atomic<int> g_signal{0};

extern "C" void onInterrupt(int signal) {
  if (g_signal.exchange(signal) != 0) {
    // The second signal: stop now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

const std::atomic<int>& watchInterrupts() {
  static const bool installed = [] {
    struct sigaction action = {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return true;
  }();
  (void)installed;
  return g_signal;
}

}  // namespace quadsim
