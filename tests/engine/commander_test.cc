// The commander (engine/control/commander.h): timeline commands -> Setpoint, the moving set
// points of goto and land, landing detection, and the pilot stick mapping of the
// Diponegoro rig (+-65 deg of stick -> +-20 deg of attitude, throttle 27 deg -> 2 m).
#include "engine/control/commander.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "engine/core/euler.h"

namespace quadsim {
namespace {

using Events = std::vector<std::pair<std::string, std::string>>;

constexpr double kControlDt_s = 0.002;  // the cascaded controller's 500 Hz period

Estimate estimateAt(const Eigen::Vector3d& p, double yaw_deg = 0) {
  Estimate e;
  e.p_WB = p;
  e.q_WB = quatFromEuler(0, 0, degToRad(yaw_deg));
  return e;
}

Command takeoff(double altitude_m) {
  Command c;
  c.kind = Command::Kind::kTakeoff;
  c.altitude_m = altitude_m;
  return c;
}

Command gotoCommand(const Eigen::Vector3d& p, double speed_mps = 0) {
  Command c;
  c.kind = Command::Kind::kGoto;
  c.position_m = p;
  c.speed_mps = speed_mps;
  return c;
}

Command simple(Command::Kind kind, double speed_mps = 0) {
  Command c;
  c.kind = kind;
  c.speed_mps = speed_mps;
  return c;
}

Command sticks(double throttle, double roll, double pitch, double yaw) {
  Command c;
  c.kind = Command::Kind::kSticks;
  c.throttle_deg = throttle;
  c.roll_deg = roll;
  c.pitch_deg = pitch;
  c.yaw_stick_deg = yaw;
  return c;
}

class CommanderTest : public ::testing::Test {
 protected:
  CommanderTest() : commander_([this](const std::string& k, const std::string& d) { events_.emplace_back(k, d); }) {}

  void run(double seconds, const Estimate& est, bool on_ground) {
    const int n = static_cast<int>(std::lround(seconds / kControlDt_s));
    for (int i = 0; i < n; ++i) commander_.update(kControlDt_s, est, on_ground);
  }

  Events events_;
  Commander commander_;
};

TEST_F(CommanderTest, TakeoffArmsHoldsXyAndRecordsTheAltitudeStep) {
  // GIVEN a disarmed vehicle on the ground at (1, 2) facing 30 deg.
  const Estimate ground = estimateAt({1, 2, 0.055}, 30);
  EXPECT_FALSE(commander_.armed());
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kIdle);

  // WHEN it is told to take off to 10 m.
  commander_.apply(takeoff(10), ground);

  // THEN it arms by itself, holds x, y and yaw, and asks for 10 m.
  EXPECT_TRUE(commander_.armed());
  EXPECT_EQ(events_, (Events{{"arm", ""}, {"takeoff", "to 10 m"}}));
  const Setpoint& sp = commander_.setpoint();
  EXPECT_EQ(sp.mode, Setpoint::Mode::kPosition);
  EXPECT_EQ(sp.p_W, Eigen::Vector3d(1, 2, 10));
  EXPECT_EQ(sp.v_ff_W, Eigen::Vector3d::Zero());
  EXPECT_NEAR(sp.yaw_rad, degToRad(30), 1e-12);
  double from = -1, to = -1;
  ASSERT_TRUE(commander_.takeAltitudeStep(&from, &to));
  EXPECT_DOUBLE_EQ(from, 0.055);
  EXPECT_DOUBLE_EQ(to, 10);
  EXPECT_FALSE(commander_.takeAltitudeStep(&from, &to));  // taken once
  // The set point does not move by itself after a takeoff.
  run(1.0, ground, true);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(1, 2, 10));
  EXPECT_TRUE(commander_.armed());
}

TEST_F(CommanderTest, ArmTwiceIsOneEventAndLeavesTheMotorsIdle) {
  Command arm;
  arm.kind = Command::Kind::kArm;
  commander_.apply(arm, estimateAt({0, 0, 0}));
  commander_.apply(arm, estimateAt({0, 0, 0}));
  EXPECT_TRUE(commander_.armed());
  EXPECT_EQ(events_, (Events{{"arm", ""}}));
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kIdle);
}

TEST_F(CommanderTest, GotoMovesTheSetPointAtSpeedWithFeedForwardAndStops) {
  // GIVEN a vehicle hovering at (1, 2, 10).
  const Estimate hover = estimateAt({1, 2, 10});
  commander_.apply(takeoff(10), estimateAt({1, 2, 0.055}));
  double from, to;
  commander_.takeAltitudeStep(&from, &to);
  events_.clear();

  // WHEN it is sent 5 m away horizontally, (4, 3) along (0.8, 0.6), at 1 m/s.
  commander_.apply(gotoCommand({5, 5, 10}, 1.0), hover);
  EXPECT_EQ(events_, (Events{{"goto", "5 5 10 at 1 m/s"}}));
  EXPECT_FALSE(commander_.takeAltitudeStep(&from, &to));  // level: no altitude step

  // THEN after 2 s the set point is 2 m along the way, fed forward at 1 m/s ...
  run(2.0, hover, false);
  const Eigen::Vector3d dir(0.8, 0.6, 0);
  EXPECT_NEAR((commander_.setpoint().p_W - (Eigen::Vector3d(1, 2, 10) + 2 * dir)).norm(), 0, 1e-9);
  EXPECT_NEAR((commander_.setpoint().v_ff_W - dir).norm(), 0, 1e-12);
  // ... and after 5 s it is on the target, exactly, with no feed-forward left.
  run(3.1, hover, false);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(5, 5, 10));
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d::Zero());
  run(1.0, hover, false);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(5, 5, 10));
}

TEST_F(CommanderTest, GotoDefaultsTo2MpsSetsYawAndRecordsAClimb) {
  commander_.apply(takeoff(10), estimateAt({0, 0, 0.055}));
  double from, to;
  commander_.takeAltitudeStep(&from, &to);
  events_.clear();
  Command c = gotoCommand({0, 0, 14});
  c.yaw_rad = degToRad(90);
  commander_.apply(c, estimateAt({0, 0, 10}));
  EXPECT_EQ(events_, (Events{{"goto", "0 0 14 at 2 m/s"}}));
  EXPECT_NEAR(commander_.setpoint().yaw_rad, degToRad(90), 1e-12);
  // The step is from the set point (10 m), not from the vehicle.
  ASSERT_TRUE(commander_.takeAltitudeStep(&from, &to));
  EXPECT_DOUBLE_EQ(from, 10);
  EXPECT_DOUBLE_EQ(to, 14);
  run(1.0, estimateAt({0, 0, 10}), false);
  EXPECT_NEAR(commander_.setpoint().p_W.z(), 12, 1e-9);
  EXPECT_NEAR(commander_.setpoint().v_ff_W.z(), 2, 1e-12);
}

TEST_F(CommanderTest, HoldStopsAGotoWhereTheVehicleIs) {
  commander_.apply(takeoff(10), estimateAt({0, 0, 0.055}));
  commander_.apply(gotoCommand({10, 0, 10}, 1.0), estimateAt({0, 0, 10}));
  run(1.0, estimateAt({0, 0, 10}), false);
  events_.clear();
  commander_.apply(simple(Command::Kind::kHold), estimateAt({0.5, 0.25, 9.5}, 45));
  EXPECT_EQ(events_, (Events{{"hold", "at 0.5 0.25 9.5"}}));
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(0.5, 0.25, 9.5));
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d::Zero());
  EXPECT_NEAR(commander_.setpoint().yaw_rad, degToRad(45), 1e-12);
  run(1.0, estimateAt({0.5, 0.25, 9.5}), false);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(0.5, 0.25, 9.5));
}

TEST_F(CommanderTest, LandDescendsAtHalfAMetrePerSecondNeverMoreThan1mBelow) {
  // GIVEN a vehicle hovering at (3, 4, 10).
  commander_.apply(takeoff(10), estimateAt({3, 4, 0.055}));
  events_.clear();
  const Estimate hover = estimateAt({3, 4, 10});

  // WHEN it lands with the default speed.
  commander_.apply(simple(Command::Kind::kLand), hover);
  EXPECT_EQ(events_, (Events{{"land", "at 0.5 m/s"}}));
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(3, 4, 10));

  // THEN the set point sinks at 0.5 m/s with a -0.5 m/s feed-forward ...
  run(1.0, hover, false);
  EXPECT_NEAR(commander_.setpoint().p_W.z(), 9.5, 1e-9);
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d(0, 0, -0.5));
  // ... but a vehicle that does not follow (stuck at 10 m) keeps it within 1 m.
  run(3.0, hover, false);
  EXPECT_DOUBLE_EQ(commander_.setpoint().p_W.z(), 9.0);
  EXPECT_TRUE(commander_.armed());
}

TEST_F(CommanderTest, LandAtAGivenSpeed) {
  commander_.apply(takeoff(10), estimateAt({0, 0, 0.055}));
  events_.clear();
  commander_.apply(simple(Command::Kind::kLand, 1.5), estimateAt({0, 0, 10}));
  EXPECT_EQ(events_, (Events{{"land", "at 1.5 m/s"}}));
  // The vehicle follows 0.2 m behind; the set point sinks 1.5 m/s x 0.5 s.
  run(0.5, estimateAt({0, 0, 9.45}), false);
  EXPECT_NEAR(commander_.setpoint().p_W.z(), 9.25, 1e-9);
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d(0, 0, -1.5));
}

TEST_F(CommanderTest, DisarmsAfterHalfASecondOnTheGround) {
  commander_.apply(takeoff(2), estimateAt({0, 0, 0.055}));
  commander_.apply(simple(Command::Kind::kLand), estimateAt({0, 0, 0.3}));
  events_.clear();
  const Estimate ground = estimateAt({0, 0, 0.055});

  // GIVEN 0.4 s on the ground, one control period off it (a bounce), 0.4 s on again:
  // the timer restarts, so it is still armed.
  run(0.4, ground, true);
  commander_.update(kControlDt_s, ground, false);
  run(0.4, ground, true);
  EXPECT_TRUE(commander_.armed());
  EXPECT_TRUE(events_.empty());

  // WHEN the vehicle then stays down: 0.5 s after the bounce it disarms, not earlier.
  run(0.1 - kControlDt_s, ground, true);  // 0.498 s on the ground
  EXPECT_TRUE(commander_.armed());
  commander_.update(kControlDt_s, ground, true);  // 0.500 s
  EXPECT_FALSE(commander_.armed());
  EXPECT_EQ(events_, (Events{{"landed", ""}, {"disarm", "landed"}}));
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kIdle);
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d::Zero());
  // Once disarmed nothing more happens.
  run(1.0, ground, true);
  EXPECT_EQ(events_.size(), 2u);
}

TEST_F(CommanderTest, OnTheGroundWithoutLandingDoesNotDisarm) {
  // A takeoff that has not left the ground yet must not count as a landing.
  commander_.apply(takeoff(5), estimateAt({0, 0, 0.055}));
  run(2.0, estimateAt({0, 0, 0.055}), true);
  EXPECT_TRUE(commander_.armed());
}

TEST_F(CommanderTest, HoldGotoLandWhileDisarmedAreRejected) {
  const Estimate ground = estimateAt({0, 0, 0.055});
  commander_.apply(simple(Command::Kind::kHold), ground);
  commander_.apply(gotoCommand({1, 1, 1}), ground);
  commander_.apply(simple(Command::Kind::kLand), ground);
  EXPECT_EQ(events_, (Events{{"rejected", "hold while disarmed"},
                             {"rejected", "goto while disarmed"},
                             {"rejected", "land while disarmed"}}));
  EXPECT_FALSE(commander_.armed());
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kIdle);
  double from, to;
  EXPECT_FALSE(commander_.takeAltitudeStep(&from, &to));
  run(1.0, ground, true);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d::Zero());
}

TEST_F(CommanderTest, SticksMapFullScaleTo20DegAndThrottle27DegTo2m) {
  // GIVEN the rig's mapping: +-65 deg of stick is +-20 deg of attitude, and the throttle
  // stick is an altitude, 27 deg (the rig's hover point) = 2 m, linear from 0.
  const Estimate est = estimateAt({1, -1, 0.055});
  commander_.apply(sticks(27, 65, -65, 32.5), est);
  EXPECT_TRUE(commander_.armed());  // sticks arm like a pilot's throttle-up
  EXPECT_EQ(events_, (Events{{"arm", ""}, {"sticks", "throttle 27 roll 65 pitch -65 yaw 32.5 deg"}}));
  const Setpoint& sp = commander_.setpoint();
  EXPECT_EQ(sp.mode, Setpoint::Mode::kAttitude);
  EXPECT_NEAR(sp.roll_rad, degToRad(20), 1e-12);
  EXPECT_NEAR(sp.pitch_rad, degToRad(-20), 1e-12);
  EXPECT_NEAR(sp.yaw_rad, degToRad(10), 1e-12);
  EXPECT_NEAR(sp.p_W.z(), 2.0, 1e-12);
  EXPECT_EQ(sp.p_W.head<2>(), Eigen::Vector2d(1, -1));

  commander_.apply(sticks(0, 0, 0, 0), est);
  EXPECT_DOUBLE_EQ(commander_.setpoint().p_W.z(), 0.0);
  EXPECT_DOUBLE_EQ(commander_.setpoint().roll_rad, 0.0);
  commander_.apply(sticks(65, -32.5, 13, -65), est);
  EXPECT_NEAR(commander_.setpoint().p_W.z(), 65 * 2.0 / 27, 1e-12);  // 4.81 m at full throttle
  EXPECT_NEAR(commander_.setpoint().roll_rad, degToRad(-10), 1e-12);
  EXPECT_NEAR(commander_.setpoint().pitch_rad, degToRad(4), 1e-12);
  EXPECT_NEAR(commander_.setpoint().yaw_rad, degToRad(-20), 1e-12);
  EXPECT_DOUBLE_EQ(kStickFullScaleDeg, 65.0);
  EXPECT_DOUBLE_EQ(kStickAttitudeDeg, 20.0);
  EXPECT_DOUBLE_EQ(kThrottleAltitudePerDeg_m * 27, 2.0);
}

TEST_F(CommanderTest, GotoFromSticksStartsAtTheVehicle) {
  commander_.apply(sticks(27, 0, 0, 0), estimateAt({0, 0, 0.055}));
  commander_.apply(gotoCommand({0, 0, 5}, 1.0), estimateAt({2, 0, 2}));
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kPosition);
  EXPECT_EQ(commander_.setpoint().p_W, Eigen::Vector3d(2, 0, 2));
}

TEST_F(CommanderTest, DisarmSetsIdleOnceAndCutsFeedForward) {
  commander_.apply(takeoff(10), estimateAt({0, 0, 0.055}));
  commander_.apply(gotoCommand({10, 0, 10}, 1.0), estimateAt({0, 0, 10}));
  run(0.5, estimateAt({0, 0, 10}), false);
  events_.clear();
  commander_.apply(simple(Command::Kind::kDisarm), estimateAt({0, 0, 10}));
  EXPECT_FALSE(commander_.armed());
  EXPECT_EQ(commander_.setpoint().mode, Setpoint::Mode::kIdle);
  EXPECT_EQ(commander_.setpoint().v_ff_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(events_, (Events{{"disarm", "commanded"}}));
  // The goto is over: the set point stays put.
  const Eigen::Vector3d p = commander_.setpoint().p_W;
  run(1.0, estimateAt({0, 0, 10}), false);
  EXPECT_EQ(commander_.setpoint().p_W, p);
  commander_.disarm("crash");  // already disarmed: no second event
  EXPECT_EQ(events_.size(), 1u);
}

}  // namespace
}  // namespace quadsim
