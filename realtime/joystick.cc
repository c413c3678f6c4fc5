#include "realtime/joystick.h"

#include <fcntl.h>
#include <linux/joystick.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "engine/core/errors.h"

namespace quadsim {
namespace {

constexpr double kFullScale = 32767.0;
constexpr double kStickDeg = 65.0;  // +-65 deg of stick, as the Diponegoro rig

double quantised(double deg) { return std::round(deg * 1000.0) / 1000.0; }

// -1..1, with the centre dead-band removed and the rest rescaled to keep full travel.
double centred(int16_t raw, double deadband, bool invert) {
  double v = std::clamp(static_cast<double>(raw) / kFullScale, -1.0, 1.0);
  if (invert) v = -v;
  const double mag = std::abs(v);
  if (mag <= deadband) return 0;
  return std::copysign((mag - deadband) / (1 - deadband), v);
}

int16_t axis(const std::array<int16_t, 256>& axes, int i) { return axes[static_cast<size_t>(i)]; }

}  // namespace

StickAngles sticksFromAxes(const PilotConfig& c, const std::array<int16_t, 256>& axes) {
  StickAngles s;
  double t = std::clamp(static_cast<double>(axis(axes, c.throttle_axis)) / kFullScale, -1.0, 1.0);
  if (c.invert_throttle) t = -t;
  s.throttle_deg = quantised((t + 1) / 2 * kStickDeg);
  s.roll_deg = quantised(kStickDeg * centred(axis(axes, c.roll_axis), c.deadband, c.invert_roll));
  s.pitch_deg = quantised(kStickDeg * centred(axis(axes, c.pitch_axis), c.deadband, c.invert_pitch));
  s.yaw_deg = quantised(kStickDeg * centred(axis(axes, c.yaw_axis), c.deadband, c.invert_yaw));
  // No negative zero in the log.
  for (double* v : {&s.throttle_deg, &s.roll_deg, &s.pitch_deg, &s.yaw_deg})
    if (*v == 0) *v = 0;
  return s;
}

Joystick::Joystick(const std::string& device, const PilotConfig& config) : device_(device), config_(config) {
  // Throttle at rest is the bottom of its travel, not the middle.
  axes_[static_cast<size_t>(config.throttle_axis)] = config.invert_throttle ? 32767 : -32767;
  fd_ = open(device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw RuntimeFailure("no joystick at " + device + " (" + std::strerror(errno) +
                         "): plug one in, check the path (ls /dev/input/js*) and that you may read it");
}

Joystick::~Joystick() {
  if (fd_ >= 0) close(fd_);
}

StickAngles Joystick::poll() {
  std::array<uint8_t, 512> buf{};
  for (;;) {
    std::copy_n(partial_.begin(), partial_size_, buf.begin());
    const ssize_t n = read(fd_, buf.data() + partial_size_, buf.size() - partial_size_);
    if (n <= 0) break;  // nothing waiting (EAGAIN), or the writer went away: keep the last values
    const size_t have = partial_size_ + static_cast<size_t>(n);
    size_t at = 0;
    for (; at + sizeof(js_event) <= have; at += sizeof(js_event)) {
      js_event e;
      std::memcpy(&e, buf.data() + at, sizeof(e));
      ++events_;
      if ((e.type & ~JS_EVENT_INIT) == JS_EVENT_AXIS) axes_[e.number] = e.value;
    }
    partial_size_ = have - at;
    std::copy_n(buf.begin() + static_cast<std::ptrdiff_t>(at), partial_size_, partial_.begin());
  }
  return sticksFromAxes(config_, axes_);
}

}  // namespace quadsim
