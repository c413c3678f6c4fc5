#include "autopilot/ardupilot/firmware_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/format.h"

namespace quadsim {
namespace {

using Clock = std::chrono::steady_clock;

std::string homeArgument(const FirmwareLaunch& l) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%.9f,%.9f,%.3f,%.1f", l.home.lat_deg, l.home.lon_deg, l.home.alt_m,
                l.home_heading_deg);
  return buf;
}

// The last lines SITL wrote, for a message about why it did not come up.
std::string logTail(const std::string& work_dir) {
  std::ifstream in(work_dir + "/arducopter.log");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
    if (lines.size() > 5) lines.erase(lines.begin());
  }
  std::string out;
  for (const std::string& l : lines) out += "\n  " + l;
  return out;
}

}  // namespace

FirmwareProcess::FirmwareProcess(const FirmwareLaunch& launch) {
  if (launch.binary.empty()) {
    connectMavlink(launch);
    return;
  }
  char tmpl[] = "/tmp/quadsim-ardupilot-XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) throw RuntimeFailure(std::string("ardupilot: cannot make a working directory: ") + std::strerror(errno));
  work_dir_ = tmpl;
  try {
    spawn(launch);
    connectMavlink(launch);
  } catch (...) {
    stop();
    std::error_code ec;
    std::filesystem::remove_all(work_dir_, ec);
    throw;
  }
}

FirmwareProcess::~FirmwareProcess() {
  stop();
  if (work_dir_.empty()) return;
  if (const char* keep = std::getenv("QUADSIM_ARDUPILOT_KEEP"); keep != nullptr && *keep == '1') {
    std::fprintf(stderr, "quadsim: ardupilot: SITL's working directory (arducopter.log) kept in %s\n", work_dir_.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(work_dir_, ec);
}

std::string FirmwareProcess::lastOutput() const { return work_dir_.empty() ? std::string() : logTail(work_dir_); }

bool FirmwareProcess::logContains(const std::string& text) const {
  std::ifstream in(work_dir_ + "/arducopter.log");
  for (std::string line; std::getline(in, line);)
    if (line.find(text) != std::string::npos) return true;
  return false;
}

// fork + execv, the child in the working directory with its output in arducopter.log.
void FirmwareProcess::spawn(const FirmwareLaunch& l) {
  const std::string dir = std::filesystem::path(l.binary).parent_path().string();
  const std::string defaults = (dir.empty() ? std::string(".") : dir) + "/copter.parm," +
                               (dir.empty() ? std::string(".") : dir) + "/copter-X.parm";
  std::vector<std::string> args = {l.binary, "--model", "JSON:127.0.0.1", "-I" + std::to_string(l.instance), "-w",
                                   "--defaults", defaults, "--home", homeArgument(l), "--speedup", formatNumber(l.speedup)};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = work_dir_ + "/arducopter.log";
  const pid_t pid = ::fork();
  if (pid < 0) throw RuntimeFailure(std::string("ardupilot: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // quadsim killed outright: SITL goes with it
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    if (::chdir(work_dir_.c_str()) == 0) ::execv(argv[0], argv.data());
    std::fprintf(stderr, "exec %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  pid_ = pid;
}

// SITL opens its MAVLink port a moment after it starts: retry until it accepts.
void FirmwareProcess::connectMavlink(const FirmwareLaunch& l) {
  const auto port = static_cast<uint16_t>(5760 + 10 * l.instance);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto t0 = Clock::now();
  while (true) {
    int status = 0;
    if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw RuntimeFailure("ardupilot: " + l.binary + " exited before it accepted a MAVLink connection on TCP " +
                           std::to_string(port) + "; its last output:" + logTail(work_dir_));
    }
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) throw RuntimeFailure(std::string("ardupilot: socket: ") + std::strerror(errno));
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0) {
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
      tcp_fd_ = fd;
      return;
    }
    ::close(fd);
    if (std::chrono::duration<double>(Clock::now() - t0).count() > l.connect_timeout_s && l.binary.empty())
      throw RuntimeFailure("ardupilot: nothing accepted a MAVLink connection on TCP 127.0.0.1:" + std::to_string(port) +
                           " within " + formatNumber(l.connect_timeout_s) + " s (startup_timeout_s): is arducopter "
                           "running with --model JSON:127.0.0.1 -I" + std::to_string(l.instance) +
                           " (it waits for quadsim on that port before it boots)? Or set controller.gcs: false");
    if (std::chrono::duration<double>(Clock::now() - t0).count() > l.connect_timeout_s)
      throw RuntimeFailure("ardupilot: " + l.binary + " did not accept a MAVLink connection on TCP " +
                           std::to_string(port) + " within " + std::to_string(l.connect_timeout_s) +
                           " s; its last output:" + logTail(work_dir_));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void FirmwareProcess::receive(std::vector<uint8_t>* bytes) {
  if (tcp_fd_ < 0) return;
  uint8_t buf[4096];
  while (true) {
    const ssize_t n = ::recv(tcp_fd_, buf, sizeof(buf), MSG_DONTWAIT);
    if (n <= 0) return;
    mavlink_bytes_ += static_cast<uint64_t>(n);
    bytes->insert(bytes->end(), buf, buf + n);
  }
}

bool FirmwareProcess::send(const std::vector<uint8_t>& bytes) {
  if (tcp_fd_ < 0) return false;
  size_t done = 0;
  int waits = 0;  // up to 1 s for a reader that does not read
  while (done < bytes.size()) {
    const ssize_t n = ::send(tcp_fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) && ++waits < 10000) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      continue;
    }
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

void FirmwareProcess::stop() {
  if (tcp_fd_ >= 0) {
    ::close(tcp_fd_);
    tcp_fd_ = -1;
  }
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  for (int i = 0; i < 100; ++i) {  // up to 1 s to exit by itself
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

}  // namespace quadsim
