// LinkFaultModel (faults/link_fault.h): per-packet decisions at the configured rates,
// reproducible by seed, and the composition of link faults in FaultSet.
#include "faults/link_fault.h"

#include <gtest/gtest.h>

#include <cmath>

#include "faults/fault_set.h"
#include "tests/faults/fault_from.h"

namespace quadsim {
namespace {

using test::faultFrom;
using test::quadVehicle;

TEST(LinkFault, HealthyLinkDeliversEverything) {
  LinkFaultModel link(1, 0.001);
  for (int i = 0; i < 1000; ++i) {
    const PacketDecision d = link.decide({}, 36);
    EXPECT_FALSE(d.drop);
    EXPECT_FALSE(d.corrupt);
    EXPECT_FALSE(d.duplicate);
    EXPECT_EQ(d.delay_ticks, 0);
  }
}

TEST(LinkFault, RatesMatchThePercentages) {
  LinkFaultModel link(9, 0.001);
  LinkFaultConfig c;
  c.loss_pct = 20;
  c.corrupt_pct = 10;
  c.duplicate_pct = 5;
  c.delay_s = 0.05;
  const int n = 100000;
  int drops = 0, corrupt = 0, dups = 0, delivered = 0;
  for (int i = 0; i < n; ++i) {
    const PacketDecision d = link.decide(c, 16);
    EXPECT_EQ(d.delay_ticks, 50);
    if (d.drop) {
      ++drops;
      continue;
    }
    ++delivered;
    if (d.corrupt) {
      ++corrupt;
      EXPECT_LT(d.corrupt_byte, 16u);
      EXPECT_NE(d.corrupt_xor, 0);
    }
    dups += d.duplicate;
  }
  // Binomial sd: 0.4/sqrt(n) = 0.13 % for the drops; bounds are ~4 sd.
  EXPECT_NEAR(drops / double(n), 0.20, 0.005);
  EXPECT_NEAR(corrupt / double(delivered), 0.10, 0.005);
  EXPECT_NEAR(dups / double(delivered), 0.05, 0.004);
}

TEST(LinkFault, ReproducibleBySeedAndCorruptionFlipsOneByte) {
  LinkFaultConfig c;
  c.corrupt_pct = 50;
  LinkFaultModel a(3, 0.001), b(3, 0.001), other(4, 0.001);
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    const PacketDecision da = a.decide(c, 8), db = b.decide(c, 8), dc = other.decide(c, 8);
    EXPECT_EQ(da.corrupt, db.corrupt);
    EXPECT_EQ(da.corrupt_byte, db.corrupt_byte);
    EXPECT_EQ(da.corrupt_xor, db.corrupt_xor);
    differs = differs || da.corrupt != dc.corrupt || da.corrupt_byte != dc.corrupt_byte;
    if (da.corrupt) {
      std::vector<uint8_t> packet(8, 0xAA);
      applyCorruption(da, &packet);
      int changed = 0;
      for (size_t k = 0; k < 8; ++k) changed += packet[k] != 0xAA;
      EXPECT_EQ(changed, 1);
      EXPECT_EQ(packet[da.corrupt_byte], 0xAA ^ da.corrupt_xor);
    }
  }
  EXPECT_TRUE(differs);
}

TEST(LinkFault, AKeyedDecisionDependsOnTheKeyNotOnThePacketsBefore) {
  LinkFaultConfig c;
  c.loss_pct = 30;
  c.corrupt_pct = 30;
  LinkFaultModel a(5, 0.001), b(5, 0.001), other_seed(6, 0.001);
  for (int i = 0; i < 100; ++i) b.decide(c, 16);  // b's stream has moved on; keyed draws do not care
  int dropped = 0, differs = 0;
  for (uint64_t key = 0; key < 2000; ++key) {
    const PacketDecision da = a.decideKeyed(c, 16, key), db = b.decideKeyed(c, 16, key);
    EXPECT_EQ(da.drop, db.drop);
    EXPECT_EQ(da.corrupt, db.corrupt);
    EXPECT_EQ(da.corrupt_byte, db.corrupt_byte);
    EXPECT_EQ(da.corrupt_xor, db.corrupt_xor);
    dropped += da.drop;
    differs += da.drop != other_seed.decideKeyed(c, 16, key).drop;
  }
  EXPECT_NEAR(dropped, 600, 5 * std::sqrt(2000 * 0.3 * 0.7));
  EXPECT_GT(differs, 400);  // another seed, other decisions
}

TEST(LinkFault, FaultSetComposesActiveLinkFaults) {
  FaultSet set(quadVehicle(), 1, 0.001);
  set.activate(faultFrom("{link: true, kind: loss, pct: 20}"), 0);
  set.activate(faultFrom("{link: true, kind: loss, pct: 50, ramp_s: 1}"), 0);
  set.activate(faultFrom("{link: true, kind: delay, delay_s: 0.02}"), 0);
  set.activate(faultFrom("{link: true, kind: corrupt, pct: 10, duration_s: 1}"), 0);
  // Halfway through the ramp: 1 - 0.8 * 0.75 = 40 %; at full: 1 - 0.8 * 0.5 = 60 %.
  EXPECT_DOUBLE_EQ(set.linkFaults(500).loss_pct, 40);
  EXPECT_DOUBLE_EQ(set.linkFaults(1500).loss_pct, 60);
  EXPECT_DOUBLE_EQ(set.linkFaults(500).corrupt_pct, 10);
  EXPECT_EQ(set.linkFaults(1500).corrupt_pct, 0);  // its duration is over
  EXPECT_DOUBLE_EQ(set.linkFaults(1500).delay_s, 0.02);
  EXPECT_EQ(set.decidePacket(1500, 36).delay_ticks, 20);
}

}  // namespace
}  // namespace quadsim
