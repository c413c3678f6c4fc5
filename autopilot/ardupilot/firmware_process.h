// The arducopter SITL process quadsim starts itself (controller.firmware), and the MAVLink
// TCP connection that makes it boot: SITL waits for a client on 5760 + 10 instance before
// it sends a servo packet. The bytes on that connection are the ground-station session's
// (autopilot/mavlink/gcs_session.h); this class only moves them. With no binary it only
// connects (a SITL started by hand).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "autopilot/common/child_process.h"
#include "engine/core/geodetic.h"

namespace quadsim {

struct FirmwareLaunch {
  std::string binary;  // .../arducopter; copter.parm and copter-X.parm beside it ("" = connect only)
  int instance = 0;
  GeodeticPoint home;      // --home lat,lon,alt,heading
  double home_heading_deg = 0;  // clockwise from north
  double connect_timeout_s = 30;  // wall clock, for SITL's MAVLink port to accept
  double speedup = 1;             // --speedup: SITL's pace against the wall clock
};

class FirmwareProcess {
 public:
  /// Starts the binary in a fresh temporary working directory (SITL writes eeprom.bin,
  /// logs/ and terrain/ there; its output goes to arducopter.log) and connects to its
  /// MAVLink port. Throws RuntimeFailure naming what failed.
  explicit FirmwareProcess(const FirmwareLaunch& launch);
  /// Kills the process and removes the working directory (kept, and its path printed,
  /// when the environment has QUADSIM_ARDUPILOT_KEEP=1).
  ~FirmwareProcess();
  FirmwareProcess(const FirmwareProcess&) = delete;
  FirmwareProcess& operator=(const FirmwareProcess&) = delete;

  /// Appends what SITL sent on the MAVLink socket to *bytes (never blocks).
  void receive(std::vector<uint8_t>* bytes);
  /// Sends bytes on the MAVLink socket (blocks only while the kernel's buffer is full);
  /// false once the connection is gone.
  bool send(const std::vector<uint8_t>& bytes);
  /// Stops the process (SIGTERM to its group, then SIGKILL); idempotent.
  void stop();
  /// The last lines SITL wrote (each after a newline and two spaces), for messages.
  std::string lastOutput() const;
  /// Whether a line of SITL's output (arducopter.log) contains `text`.
  bool logContains(const std::string& text) const;
  uint64_t mavlinkBytes() const { return mavlink_bytes_; }
  const std::string& workDir() const { return work_dir_; }

 private:
  void spawn(const FirmwareLaunch& launch);
  void connectMavlink(const FirmwareLaunch& launch);

  std::string work_dir_;
  std::unique_ptr<ChildProcess> child_;  // null: a SITL started by hand
  int tcp_fd_ = -1;
  uint64_t mavlink_bytes_ = 0;
};

}  // namespace quadsim
