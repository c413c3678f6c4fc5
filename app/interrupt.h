// SIGINT and SIGTERM during a run (README, exit codes): the first signal lets the current tick
// finish and the outputs be written with status "interrupted"; a second one ends the
// process at once, as the default action would.
#pragma once

#include <atomic>

namespace quadsim {

/// Installs the handlers (once; later calls return the same flag) and returns the flag they
/// set: 0 until a signal arrives, then its number.
const std::atomic<int>& watchInterrupts();

/// The exit code of a run stopped by signal `signal`: 128 + the signal's number (130 for
/// SIGINT, 143 for SIGTERM), as a shell reports a process the signal killed.
inline int interruptedExitCode(int signal) { return 128 + signal; }

}  // namespace quadsim
