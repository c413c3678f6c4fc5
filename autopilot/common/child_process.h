// A firmware process quadsim starts itself (issue 13, `firmware:` of an autopilot
// controller): its own process group (a Ctrl-C at the terminal reaches quadsim, which then
// stops it), a working directory, its console in a log file, killed with quadsim if quadsim
// dies, and stopped at the end, also on error or interrupt (the destructor).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace quadsim {

struct ChildSpec {
  std::vector<std::string> argv;  // argv[0]: the executable's path
  std::vector<std::string> env;   // "NAME=value" added to quadsim's environment
  std::string work_dir;           // must exist
  std::string log_path;           // stdout and stderr, truncated
  std::string name;               // for messages ("px4")
};

class ChildProcess {
 public:
  /// Starts the process. Throws RuntimeFailure when fork fails; an exec failure shows as
  /// an exit with status 127 and "exec ...: reason" in the log.
  explicit ChildProcess(const ChildSpec& spec);
  /// stop().
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// True once the process has ended (reaped; never blocks).
  bool exited();
  /// "exited with status N" or "killed by signal N" once exited(), else "running".
  std::string status() const;
  /// SIGTERM to the process group, up to grace_s for it to end, then SIGKILL; idempotent.
  void stop(double grace_s = 3.0);
  /// The last `lines` lines of the log, each after a newline and two spaces, for messages.
  std::string lastOutput(size_t lines = 8) const;
  /// Whether a line of the log contains `text`.
  bool logContains(const std::string& text) const;
  const ChildSpec& spec() const { return spec_; }
  pid_t pid() const { return pid_; }

 private:
  ChildSpec spec_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int wait_status_ = 0;
};

}  // namespace quadsim
