#include "engine/control/commander.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/euler.h"
#include "engine/core/format.h"

namespace quadsim {
namespace {

constexpr double kDefaultGotoSpeed_mps = 2.0;
constexpr double kDefaultLandSpeed_mps = 0.5;
constexpr double kLandedAfter_s = 0.5;  // on the ground this long while landing: disarm

double yawOf(const Estimate& e) { return eulerFromQuat(e.q_WB)[2]; }

}  // namespace

Commander::Commander(EventSink event) : event_(std::move(event)) {}

void Commander::apply(const Command& c, const Estimate& est) {
  using Kind = Command::Kind;
  auto arm = [&] {
    if (armed_) return;
    armed_ = true;
    event_("arm", "");
  };
  switch (c.kind) {
    case Kind::kArm:
      arm();
      return;
    case Kind::kDisarm:
      disarm("commanded");
      return;
    case Kind::kTakeoff: {
      arm();
      // Already holding a position (in the air): the step is from the set point, as for goto.
      const Eigen::Vector3d from = setpoint_.mode == Setpoint::Mode::kPosition ? setpoint_.p_W : est.p_WB;
      setpoint_ = Setpoint{};
      setpoint_.mode = Setpoint::Mode::kPosition;
      setpoint_.p_W = {from.x(), from.y(), c.altitude_m};
      setpoint_.yaw_rad = yawOf(est);
      phase_ = Phase::kFlying;
      step_pending_ = true;
      step_from_m_ = from.z();
      step_to_m_ = c.altitude_m;
      event_("takeoff", "to " + formatNumber(c.altitude_m) + " m");
      return;
    }
    case Kind::kHold:
      if (!armed_) return event_("rejected", "hold while disarmed");
      setpoint_.mode = Setpoint::Mode::kPosition;
      setpoint_.p_W = est.p_WB;
      setpoint_.v_ff_W.setZero();
      setpoint_.yaw_rad = yawOf(est);
      phase_ = Phase::kFlying;
      event_("hold", "at " + formatNumber(est.p_WB.x()) + " " + formatNumber(est.p_WB.y()) + " " + formatNumber(est.p_WB.z()));
      return;
    case Kind::kGoto:
      if (!armed_) return event_("rejected", "goto while disarmed");
      if (setpoint_.mode != Setpoint::Mode::kPosition) {
        setpoint_.mode = Setpoint::Mode::kPosition;
        setpoint_.p_W = est.p_WB;
      }
      goto_target_ = c.position_m;
      goto_speed_mps_ = c.speed_mps > 0 ? c.speed_mps : kDefaultGotoSpeed_mps;
      if (c.yaw_rad) setpoint_.yaw_rad = *c.yaw_rad;
      if (std::abs(goto_target_.z() - setpoint_.p_W.z()) > 1e-6) {
        step_pending_ = true;
        step_from_m_ = setpoint_.p_W.z();
        step_to_m_ = goto_target_.z();
      }
      phase_ = Phase::kGoto;
      event_("goto", formatNumber(c.position_m.x()) + " " + formatNumber(c.position_m.y()) + " " +
                         formatNumber(c.position_m.z()) + " at " + formatNumber(goto_speed_mps_) + " m/s");
      return;
    case Kind::kLand:
      if (!armed_) return event_("rejected", "land while disarmed");
      if (setpoint_.mode != Setpoint::Mode::kPosition) {
        setpoint_.mode = Setpoint::Mode::kPosition;
        setpoint_.yaw_rad = yawOf(est);
      }
      setpoint_.p_W = est.p_WB;
      land_speed_mps_ = c.speed_mps > 0 ? c.speed_mps : kDefaultLandSpeed_mps;
      ground_updates_ = 0;
      phase_ = Phase::kLanding;
      event_("land", "at " + formatNumber(land_speed_mps_) + " m/s");
      return;
    case Kind::kMode:
      // The scenario reader refuses `mode` and `param` for the built-in controllers.
      return event_("rejected", "mode " + c.mode + ": the built-in controllers have no flight modes");
    case Kind::kParam:
      return event_("rejected", "param: the built-in controllers have no parameters to set");
    case Kind::kSticks: {
      arm();
      const double k = kStickAttitudeDeg / kStickFullScaleDeg;
      setpoint_.mode = Setpoint::Mode::kAttitude;
      setpoint_.roll_rad = degToRad(k * c.roll_deg);
      setpoint_.pitch_rad = degToRad(k * c.pitch_deg);
      setpoint_.yaw_rad = degToRad(k * c.yaw_stick_deg);
      setpoint_.p_W = {est.p_WB.x(), est.p_WB.y(), kThrottleAltitudePerDeg_m * c.throttle_deg};
      setpoint_.v_ff_W.setZero();
      phase_ = Phase::kFlying;
      event_("sticks", "throttle " + formatNumber(c.throttle_deg) + " roll " + formatNumber(c.roll_deg) + " pitch " +
                           formatNumber(c.pitch_deg) + " yaw " + formatNumber(c.yaw_stick_deg) + " deg");
      return;
    }
  }
}

void Commander::startFlying(const Eigen::Vector3d& p_W, double yaw_rad) {
  armed_ = true;
  setpoint_ = Setpoint{};
  setpoint_.mode = Setpoint::Mode::kPosition;
  setpoint_.p_W = p_W;
  setpoint_.yaw_rad = yaw_rad;
  phase_ = Phase::kFlying;
  event_("arm", "flying at the start: holding " + formatNumber(p_W.x()) + " " + formatNumber(p_W.y()) + " " +
                    formatNumber(p_W.z()));
}

void Commander::disarm(const std::string& why) {
  if (!armed_) return;
  armed_ = false;
  phase_ = Phase::kIdle;
  setpoint_.mode = Setpoint::Mode::kIdle;
  setpoint_.v_ff_W.setZero();
  event_("disarm", why);
}

void Commander::update(double dt_s, const Estimate& est, bool on_ground) {
  if (phase_ == Phase::kGoto) {
    const Eigen::Vector3d to_go = goto_target_ - setpoint_.p_W;
    const double dist = to_go.norm();
    const double stride = goto_speed_mps_ * dt_s;
    if (dist <= stride) {
      setpoint_.p_W = goto_target_;
      setpoint_.v_ff_W.setZero();
      phase_ = Phase::kFlying;
    } else {
      const Eigen::Vector3d dir = to_go / dist;
      setpoint_.p_W += stride * dir;
      setpoint_.v_ff_W = goto_speed_mps_ * dir;
    }
  } else if (phase_ == Phase::kLanding) {
    // Descend from where the vehicle is, never more than 1 m ahead of it.
    setpoint_.p_W.z() = std::max(setpoint_.p_W.z() - land_speed_mps_ * dt_s, est.p_WB.z() - 1.0);
    setpoint_.v_ff_W = {0, 0, -land_speed_mps_};
    // Counted in updates (time = count x dt, never a sum of dt).
    ground_updates_ = on_ground ? ground_updates_ + 1 : 0;
    if (static_cast<double>(ground_updates_) * dt_s >= kLandedAfter_s - 1e-9) {
      event_("landed", "");
      disarm("landed");
    }
  }
}

bool Commander::takeAltitudeStep(double* from_m, double* to_m) {
  if (!step_pending_) return false;
  step_pending_ = false;
  *from_m = step_from_m_;
  *to_m = step_to_m_;
  return true;
}

}  // namespace quadsim
