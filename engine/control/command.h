// A flight command of the timeline (DESIGN.md §5): what a pilot or a ground station asks the
// flight software to do. The Commander turns it into a set point; a controller that flies
// itself (an autopilot) takes it instead (Controller::takesCommands).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace quadsim {

struct Command {
  // kMode: a flight mode of an autopilot by its name (controller.h takesCommands()).
  // kParam: parameters of an autopilot, set now.
  enum class Kind { kArm, kDisarm, kTakeoff, kHold, kGoto, kLand, kSticks, kMode, kParam };
  Kind kind = Kind::kArm;
  double altitude_m = 0;                                 // takeoff
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // goto, world ENU
  std::optional<double> yaw_rad;                         // goto (default: keep)
  double speed_mps = 0;                                  // goto, land (0 = default)
  // Sticks: deflection angles of the pilot's sticks (the rig's own unit, degrees), mapped to
  // attitude and altitude by the Commander (kStickFullScaleDeg ...).
  double throttle_deg = 0, roll_deg = 0, pitch_deg = 0, yaw_stick_deg = 0;
  std::string mode;  // kMode: "GUIDED", "AUTO.LOITER", ...
  std::vector<std::pair<std::string, double>> params;  // kParam: name, value (in file order)
};

/// Stick angles in degrees: the `sticks` action's throttle_deg, roll_deg, pitch_deg, yaw_deg,
/// as a joystick or the timeline sets them.
struct StickAngles {
  double throttle_deg = 0, roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  bool operator==(const StickAngles&) const = default;
};

/// The sticks command for these angles.
inline Command sticksCommand(const StickAngles& a) {
  Command c;
  c.kind = Command::Kind::kSticks;
  c.throttle_deg = a.throttle_deg;
  c.roll_deg = a.roll_deg;
  c.pitch_deg = a.pitch_deg;
  c.yaw_stick_deg = a.yaw_deg;
  return c;
}

}  // namespace quadsim
