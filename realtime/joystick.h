// Pilot in the loop: a Linux joystick or an RC transmitter on USB (/dev/input/jsN, the
// kernel's joystick API: a stream of struct js_event) mapped to stick angles in degrees,
// as the `sticks` timeline action takes them (DESIGN.md §4 pilot mapping).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "engine/control/command.h"

namespace quadsim {

/// `pilot:` in a scenario: which joystick axis is which stick, the centre dead-band and the
/// axes whose sign is flipped. Axis values -32767..32767; roll, pitch and yaw map to
/// -65..65 deg (positive = the `sticks` action's positive), throttle from -32767 (0 deg) to
/// 32767 (65 deg).
struct PilotConfig {
  int throttle_axis = 2, roll_axis = 0, pitch_axis = 1, yaw_axis = 3;
  double deadband = 0.05;  // fraction of half travel around the centre (roll, pitch, yaw)
  bool invert_throttle = false, invert_roll = false, invert_pitch = false, invert_yaw = false;
};

/// The mapping alone (pure, for tests): raw axis values to stick angles, quantised to
/// 0.001 deg so that log.csv holds them exactly.
StickAngles sticksFromAxes(const PilotConfig& config, const std::array<int16_t, 256>& axes);

/// Reads js_event records from a joystick device (or anything that delivers them: a FIFO,
/// a pty) without blocking; keeps the latest value of every axis.
class Joystick {
 public:
  /// Opens `device` read-only, non-blocking; throws RuntimeFailure with a clear message
  /// when it cannot.
  Joystick(const std::string& device, const PilotConfig& config);
  ~Joystick();
  Joystick(const Joystick&) = delete;
  Joystick& operator=(const Joystick&) = delete;

  /// Drains the events waiting and returns the current stick angles.
  StickAngles poll();
  int64_t events() const { return events_; }
  const std::string& device() const { return device_; }

 private:
  std::string device_;
  PilotConfig config_;
  int fd_ = -1;
  std::array<int16_t, 256> axes_{};
  std::array<uint8_t, 8> partial_{};  // a js_event split across reads
  size_t partial_size_ = 0;
  int64_t events_ = 0;
};

}  // namespace quadsim
