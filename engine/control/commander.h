// Turns timeline commands (arm, takeoff, hold, goto, land, sticks, disarm) into the set
// point the flight controller follows, and lands: descends, detects touchdown, disarms.
#pragma once

#include <functional>
#include <string>

#include "engine/control/command.h"
#include "engine/control/controller.h"
#include "engine/estimation/estimate.h"

namespace quadsim {

/// Pilot stick mapping of the published Diponegoro pilot-in-the-loop rig (vehicles/dipo_quad):
/// +-65 deg of roll, pitch or yaw stick commands +-20 deg of attitude; the throttle stick
/// (0..65 deg) commands an altitude, linear through 27 deg -> 2 m (the rig's hover point).
constexpr double kStickFullScaleDeg = 65.0;
constexpr double kStickAttitudeDeg = 20.0;
constexpr double kThrottleAltitudePerDeg_m = 2.0 / 27.0;

class Commander {
 public:
  /// `event(kind, detail)` records what the commander did.
  using EventSink = std::function<void(const std::string& kind, const std::string& detail)>;

  explicit Commander(EventSink event);

  /// Applies a timeline command given the current estimate.
  void apply(const Command& command, const Estimate& estimate);

  /// Advances moving set points (goto, land) by dt and runs landing detection;
  /// `on_ground` is true while the vehicle touches the ground.
  void update(double dt_s, const Estimate& estimate, bool on_ground);

  /// Already flying at the start (a vehicle that starts in the air): armed, holding position
  /// p_W at yaw_rad.
  void startFlying(const Eigen::Vector3d& p_W, double yaw_rad);

  /// Cuts the motors (after a crash).
  void disarm(const std::string& why);

  bool armed() const { return armed_; }
  const Setpoint& setpoint() const { return setpoint_; }
  /// True when the last command asked for an altitude change (takeoff, goto): from, to.
  bool takeAltitudeStep(double* from_m, double* to_m);

 private:
  enum class Phase { kIdle, kFlying, kGoto, kLanding };

  EventSink event_;
  bool armed_ = false;
  Phase phase_ = Phase::kIdle;
  Setpoint setpoint_;
  Eigen::Vector3d goto_target_ = Eigen::Vector3d::Zero();
  double goto_speed_mps_ = 0;
  double land_speed_mps_ = 0;
  int ground_updates_ = 0;  // consecutive updates on the ground while landing
  bool step_pending_ = false;
  double step_from_m_ = 0, step_to_m_ = 0;
};

}  // namespace quadsim
