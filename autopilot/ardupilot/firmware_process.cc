#include "autopilot/ardupilot/firmware_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

std::string FirmwareProcess::lastOutput() const { return child_ ? child_->lastOutput(5) : std::string(); }

bool FirmwareProcess::logContains(const std::string& text) const { return child_ && child_->logContains(text); }

// The child in the working directory with its output in arducopter.log (child_process.h).
void FirmwareProcess::spawn(const FirmwareLaunch& l) {
  const std::string dir = std::filesystem::path(l.binary).parent_path().string();
  const std::string defaults = (dir.empty() ? std::string(".") : dir) + "/copter.parm," +
                               (dir.empty() ? std::string(".") : dir) + "/copter-X.parm";
  std::vector<std::string> args = {l.binary, "--model", "JSON:127.0.0.1", "-I" + std::to_string(l.instance), "-w",
                                   "--defaults", defaults, "--home", homeArgument(l), "--speedup", formatNumber(l.speedup)};
  ChildSpec spec;
  spec.name = "ardupilot";
  spec.argv = std::move(args);
  spec.work_dir = work_dir_;
  spec.log_path = work_dir_ + "/arducopter.log";
  child_ = std::make_unique<ChildProcess>(spec);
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
    if (child_ && child_->exited())
      throw RuntimeFailure("ardupilot: " + l.binary + " exited before it accepted a MAVLink connection on TCP " +
                           std::to_string(port) + "; its last output:" + lastOutput());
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
                           " s; its last output:" + lastOutput());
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
  if (child_) child_->stop(1.0);  // up to 1 s to exit by itself
}

}  // namespace quadsim
