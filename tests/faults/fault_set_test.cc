// FaultSet (faults/fault_set.h): entries, flags, events (activation, ramp completion,
// duration expiry, clearing), entry matching and the fired list.
#include "faults/fault_set.h"

#include <gtest/gtest.h>

#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using test::faultFrom;
using test::quadVehicle;

constexpr double kDt = 0.001;

TEST(FaultSet, FlagNamesFromIdOrTargetAndKind) {
  FaultSet set(quadVehicle(), 1, kDt);
  set.declare(faultFrom("{motor: 2, kind: loss, effectiveness: 0.6, id: m2}"));
  set.declare(faultFrom("{motor: 1, kind: loss, effectiveness: 0.5}"));
  set.declare(faultFrom("{motor: 1, kind: loss, effectiveness: 0.4}"));
  set.declare(faultFrom("{sensor: imu.gyro.x, kind: bias, value: 0.02}"));
  set.declare(faultFrom("{link: true, kind: loss, pct: 20}"));
  EXPECT_EQ(set.flagNames(), (std::vector<std::string>{"fault_m2", "fault_m1_loss", "fault_m1_loss_2",
                                                       "fault_imu_gyro_x_bias", "fault_link_loss"}));
  EXPECT_EQ(set.flagValues(0), (std::vector<double>{0, 0, 0, 0, 0}));
}

TEST(FaultSet, ManyFaultsOfOneKindGetNumberedNames) {
  // GIVEN 4000 faults of one kind (declaring them compared every candidate name with every
  // entry: 41 s of start-up for 4000), and an id that takes one of the numbered names
  FaultSet set(quadVehicle(), 1, kDt);
  set.declare(faultFrom("{motor: 0, kind: off, id: m0_off_3}"));
  for (int i = 0; i < 4000; ++i) set.declare(faultFrom("{motor: 0, kind: off}"));
  // THEN they are numbered in order, skipping the taken one
  const std::vector<std::string> names = set.flagNames();
  ASSERT_EQ(names.size(), 4001u);
  EXPECT_EQ(names[0], "fault_m0_off_3");
  EXPECT_EQ(names[1], "fault_m0_off");
  EXPECT_EQ(names[2], "fault_m0_off_2");
  EXPECT_EQ(names[3], "fault_m0_off_4");
  EXPECT_EQ(names[4000], "fault_m0_off_4001");
  // AND an id declared later that equals a numbered name is numbered in its turn
  set.declare(faultFrom("{motor: 1, kind: off, id: m0_off_2}"));
  EXPECT_EQ(set.flagNames().back(), "fault_m0_off_2_2");
}

TEST(FaultSet, EventsForActivationRampExpiry) {
  // GIVEN loss 0.6 on motor 2 with a 2 s ramp and 5 s duration, switched on at t = 1 s.
  FaultSet set(quadVehicle(), 1, kDt);
  const FaultSpec spec = faultFrom("{motor: 2, kind: loss, effectiveness: 0.6, duration_s: 5, ramp_s: 2, id: m2}");
  set.declare(spec);
  EXPECT_TRUE(set.update(999).empty());
  set.activate(spec, 1000);
  const std::vector<FaultEvent> on = set.update(1000);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].tick, 1000);
  EXPECT_EQ(on[0].t_s, 1.0);
  EXPECT_EQ(on[0].kind, "fault_on");
  EXPECT_EQ(on[0].detail, "motor 2 loss effectiveness 0.6 (id m2, ramp_s 2, duration_s 5)");

  EXPECT_EQ(set.flagValues(2000), std::vector<double>{0.5});
  EXPECT_DOUBLE_EQ(set.motorEffect(2, 2000, 0.5).thrust_scale, 0.8);
  EXPECT_TRUE(set.update(2999).empty());
  const std::vector<FaultEvent> full = set.update(3500);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(full[0].tick, 3000);
  EXPECT_EQ(full[0].kind, "fault_ramped");
  EXPECT_EQ(full[0].detail, "motor 2 loss effectiveness 0.6 (id m2, ramp complete)");

  EXPECT_EQ(set.motorEffect(2, 5999, 0.5).thrust_scale, 0.6);
  EXPECT_EQ(set.motorEffect(2, 6000, 0.5).thrust_scale, 1.0);
  EXPECT_EQ(set.flagValues(6000), std::vector<double>{0});
  const std::vector<FaultEvent> off = set.update(7000);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].tick, 6000);
  EXPECT_EQ(off[0].t_s, 6.0);
  EXPECT_EQ(off[0].kind, "fault_off");
  EXPECT_EQ(off[0].detail, "motor 2 loss effectiveness 0.6 (id m2, duration over)");
  EXPECT_TRUE(set.update(8000).empty());

  ASSERT_EQ(set.fired().size(), 1u);
  EXPECT_EQ(set.fired()[0].flag, "fault_m2");
  EXPECT_EQ(set.fired()[0].detail, "motor 2 loss effectiveness 0.6");
  EXPECT_EQ(set.fired()[0].on_tick, 1000);
  EXPECT_EQ(set.fired()[0].off_tick, 6000);
  EXPECT_EQ(set.fired()[0].off_reason, "duration over");
}

TEST(FaultSet, ClearById) {
  FaultSet set(quadVehicle(), 1, kDt);
  set.activate(faultFrom("{motor: 0, kind: off, id: a}"), 10);
  set.activate(faultFrom("{sensor: baro, kind: bias, value: 1, id: b}"), 10);
  set.update(10);
  EXPECT_EQ(set.clear("nope", 20), 0u);
  EXPECT_EQ(set.clear("a", 20), 1u);
  EXPECT_EQ(set.motorEffect(0, 19, 0.5).sigma, 0.0);
  EXPECT_EQ(set.motorEffect(0, 20, 0.5).sigma, 0.5);
  const std::vector<FaultEvent> ev = set.update(20);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, "fault_off");
  EXPECT_EQ(ev[0].detail, "motor 0 off (id a, cleared)");
  EXPECT_EQ(set.activeDescriptions(20), std::vector<std::string>{"sensor baro bias value 1"});
  EXPECT_EQ(set.clear("a", 30), 0u);  // already off
}

TEST(FaultSet, ClearAll) {
  FaultSet set(quadVehicle(), 1, kDt);
  set.activate(faultFrom("{motor: 0, kind: off}"), 0);
  set.activate(faultFrom("{motor: 1, kind: reversed}"), 5);
  set.activate(faultFrom("{link: true, kind: loss, pct: 10}"), 5);
  EXPECT_EQ(set.clear("all", 100), 3u);
  const std::vector<FaultEvent> ev = set.update(100);
  ASSERT_EQ(ev.size(), 6u);
  EXPECT_EQ(ev[0].kind, "fault_on");
  EXPECT_EQ(ev[0].detail, "motor 0 off");
  EXPECT_EQ(ev[5].kind, "fault_off");
  EXPECT_EQ(ev[5].detail, "link loss pct 10 (cleared)");
  EXPECT_TRUE(set.activeDescriptions(100).empty());
  EXPECT_FALSE(set.motorEffect(1, 100, 0.5).reversed);
}

TEST(FaultSet, ActivationMatchesDeclaredEntriesAndRestarts) {
  FaultSet set(quadVehicle(), 1, kDt);
  const FaultSpec spec = faultFrom("{motor: 3, kind: lag, tau_scale: 2}");
  set.declare(spec);
  set.activate(spec, 0);
  EXPECT_EQ(set.flagNames().size(), 1u);  // matched the declared entry
  set.activate(spec, 50);                 // already active: restarted
  EXPECT_EQ(set.flagNames().size(), 1u);
  const std::vector<FaultEvent> ev = set.update(50);
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[1].kind, "fault_off");
  EXPECT_EQ(ev[1].detail, "motor 3 lag tau_scale 2 (re-activated)");
  EXPECT_EQ(ev[2].kind, "fault_on");
  EXPECT_EQ(set.fired().size(), 2u);
  EXPECT_EQ(set.fired()[0].off_tick, 50);
  EXPECT_EQ(set.fired()[1].off_tick, -1);
}

TEST(FaultSet, StuckWithoutHistoryHoldsZero) {
  FaultSet set(quadVehicle(), 1, kDt);
  set.activate(faultFrom("{motor: 0, kind: stuck}"), 0);
  EXPECT_EQ(set.motorEffect(0, 0, 0.8).sigma, 0.0);
}

TEST(FaultSet, NoiseStreamsDependOnTheFaultsName) {
  // Two noise faults in one set draw from different streams ("fault.a", "fault.b").
  FaultSet set(quadVehicle(), 1, kDt);
  set.activate(faultFrom("{motor: 0, kind: noise, sigma: 0.1, id: a}"), 0);
  set.activate(faultFrom("{motor: 1, kind: noise, sigma: 0.1, id: b}"), 0);
  EXPECT_NE(set.motorEffect(0, 0, 0.5).sigma, set.motorEffect(1, 0, 0.5).sigma);
}

}  // namespace
}  // namespace quadsim
