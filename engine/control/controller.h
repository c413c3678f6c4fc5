// The flight-controller interface (DESIGN.md §2 step 4, §4 Controllers): set point +
// estimate -> motor throttle in [0, 1] per channel, at the controller's own rate.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/control/command.h"
#include "engine/control/link_totals.h"
#include "engine/core/body_state.h"
#include "engine/estimation/estimate.h"
#include "engine/sensors/sensors.h"

namespace quadsim {

/// What the vehicle is asked to do. The commander makes it from the timeline (takeoff, goto,
/// land, sticks); controllers read it.
struct Setpoint {
  enum class Mode {
    kIdle,      // disarmed or motors stopped: every command 0
    kPosition,  // hold / fly to p_W at yaw_rad; v_ff_W is a velocity feed-forward
    kAttitude,  // pilot sticks: roll_rad, pitch_rad, yaw_rad and an altitude or climb rate
  };
  Mode mode = Mode::kIdle;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // position set point, world ENU [m]
  Eigen::Vector3d v_ff_W = Eigen::Vector3d::Zero();  // velocity feed-forward [m/s]
  double speed_limit_mps = 0;                        // horizontal speed cap, 0 = default
  double yaw_rad = 0;
  double roll_rad = 0;   // kAttitude
  double pitch_rad = 0;  // kAttitude
  bool climb_rate_mode = false;  // kAttitude: follow climb_rate_mps instead of p_W.z()
  double climb_rate_mps = 0;
};

/// Something a controller in another process noticed about its link, for events.csv
/// (kind: link_failsafe, peer_lost, peer_recovered, warning).
struct ControllerEvent {
  std::string kind;
  std::string detail;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Rate at which update() runs; must divide the physics rate.
  virtual double rate_hz() const = 0;
  /// Called once per controller period with the latest estimate; writes one throttle per
  /// channel (the vector already has the rotor count). Deterministic, no wall clock.
  virtual void update(const Setpoint& setpoint, const Estimate& estimate,
                      std::vector<double>* sigma) = 0;
  /// Forgets integrator and filter state (on arming).
  virtual void reset() = 0;
  /// The flight software learnt that a motor has failed (motor-failure detection): a
  /// controller that can, re-allocates over the rest. Returns true if it did.
  virtual bool motorFailed(size_t /*channel*/) { return false; }
  /// The attitude the last update() asked the inner loops for (R_WB), when the controller
  /// has one: metrics measure attitude tracking error against it.
  virtual std::optional<Eigen::Quaterniond> attitudeTarget() const { return std::nullopt; }
  /// The collective thrust [N] and the body yaw rate [rad/s] the last update() commanded,
  /// NaN for a controller that has no such command (log.csv's set-point columns).
  virtual double thrustTarget_N() const { return std::numeric_limits<double>::quiet_NaN(); }
  virtual double yawRateTarget_radps() const { return std::numeric_limits<double>::quiet_NaN(); }

  // A controller in another process (HIL, an autopilot) sees more than the estimate: the
  // built-in controllers ignore these.

  /// Every physics tick, after the sensors: the samples the flight software sees (after the
  /// sensor faults).
  virtual void observeSamples(int64_t /*tick*/, const SensorSamples& /*samples*/) {}
  /// Right before update(): the true state and rotor speeds at `tick`.
  virtual void observeTruth(int64_t /*tick*/, const BodyState& /*truth*/, std::span<const double> /*omega_radps*/) {}
  /// The run is over (a HIL peer is told so).
  virtual void finish() {}
  /// What happened on the link since the last call, in order; the Simulation raises each
  /// as an event right after update() (also when update() throws).
  virtual std::vector<ControllerEvent> takeEvents() { return {}; }
  /// The link's totals so far, when the controller talks over one.
  virtual std::optional<LinkTotals> linkTotals() const { return std::nullopt; }

  // A controller that flies itself (an autopilot: ArduPilot, PX4). It takes the timeline's
  // flight commands itself, instead of the Commander, and runs from the first tick whether
  // it is armed or not: its own arming is one of those commands. The built-in controllers
  // and the HIL link take none (the Commander makes their set point).

  /// True for a controller that takes the timeline's flight commands itself.
  virtual bool takesCommands() const { return false; }
  /// A timeline command (arm, disarm, takeoff, hold, goto, land, mode; sticks only from a
  /// controller that can take them) at `tick`, with the estimate of that tick (where a hold
  /// holds). Only called when takesCommands(). What it sent and what the autopilot answered
  /// come out of takeEvents(); a command it cannot send is an event there too.
  virtual void command(int64_t /*tick*/, const Command& /*command*/, const Estimate& /*estimate*/) {}
};

}  // namespace quadsim
