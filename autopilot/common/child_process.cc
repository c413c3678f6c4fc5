#include "autopilot/common/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

#include "engine/core/errors.h"

namespace quadsim {

ChildProcess::ChildProcess(const ChildSpec& spec) : spec_(spec) {
  QUADSIM_DEMAND(!spec_.argv.empty());
  std::vector<std::string> args = spec_.argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = spec_.env;
  const pid_t pid = ::fork();
  if (pid < 0) throw RuntimeFailure(spec_.name + ": fork failed: " + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);                     // its own group: the terminal's Ctrl-C is quadsim's
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // quadsim killed outright: the firmware goes with it
    const int fd = ::open(spec_.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    for (std::string& e : env) ::putenv(e.data());
    if (::chdir(spec_.work_dir.c_str()) == 0) ::execv(argv[0], argv.data());
    std::fprintf(stderr, "exec %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  pid_ = pid;
  ::setpgid(pid, pid);  // also from here, so that stop() finds the group whoever runs first
}

ChildProcess::~ChildProcess() { stop(); }

bool ChildProcess::exited() {
  if (exited_ || pid_ <= 0) return exited_;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    exited_ = true;
    wait_status_ = st;
  }
  return exited_;
}

std::string ChildProcess::status() const {
  if (!exited_) return "running";
  if (WIFEXITED(wait_status_)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status_));
  if (WIFSIGNALED(wait_status_)) return "killed by signal " + std::to_string(WTERMSIG(wait_status_));
  return "ended";
}

void ChildProcess::stop(double grace_s) {
  if (pid_ <= 0) return;
  if (!exited()) {
    ::kill(-pid_, SIGTERM);
    ::kill(pid_, SIGTERM);  // also if the group could not be made
    const auto t0 = std::chrono::steady_clock::now();
    while (!exited() && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < grace_s)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(-pid_, SIGKILL);  // the group: whatever the firmware started goes too
  if (!exited()) ::kill(pid_, SIGKILL);
  if (!exited()) {
    int st = 0;
    ::waitpid(pid_, &st, 0);
    exited_ = true;
    wait_status_ = st;
  }
  pid_ = -1;
}

std::string ChildProcess::lastOutput(size_t lines) const {
  std::ifstream in(spec_.log_path);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const std::string& l : tail) out += "\n  " + l;
  return out;
}

bool ChildProcess::logContains(const std::string& text) const {
  std::ifstream in(spec_.log_path);
  for (std::string line; std::getline(in, line);)
    if (line.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace quadsim
