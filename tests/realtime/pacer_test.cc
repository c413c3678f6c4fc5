// Real-time pacing (realtime/pacer, `quadsim run --realtime`): the wall clock is a lower
// bound on a paced run's duration, a late tick counts as missed, and the simulation's
// outputs do not depend on pacing. No upper bound on time is asserted (the machine is shared).
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "realtime/pacer.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
using Clock = std::chrono::steady_clock;
using test::quadsim;
using test::readFile;
using test::Result;
using test::TempDir;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(Pacer, TicksTakeAtLeastTheirPeriod) {
  Pacer pacer(0.001, 2.0);  // 1 ms steps at twice real time: 0.5 ms per tick
  const auto t0 = Clock::now();
  pacer.start();
  for (int64_t k = 0; k < 400; ++k) pacer.endTick(k);
  EXPECT_GE(secondsSince(t0), 0.2);
  const PacingStats s = pacer.stats();
  EXPECT_EQ(s.ticks, 400);
  EXPECT_DOUBLE_EQ(s.period_s, 0.0005);
  EXPECT_GE(s.wall_s, 0.2);
  EXPECT_LE(s.tet_mean_s, s.tet_max_s);
  EXPECT_LE(s.tet_p99_s, s.tet_max_s);
}

TEST(Pacer, WorkLongerThanThePeriodIsAMissedTick) {
  Pacer pacer(0.001, 1.0);
  pacer.start();
  for (int64_t k = 0; k < 10; ++k) {
    if (k == 3 || k == 7) std::this_thread::sleep_for(std::chrono::milliseconds(3));
    pacer.endTick(k);
  }
  const PacingStats s = pacer.stats();
  // Ticks 3 and 7 ran 3 ms of a 1 ms period; the tick after each may be late too.
  EXPECT_GE(s.missed_ticks, 2);
  EXPECT_GE(s.tet_max_s, 0.003);
  EXPECT_GT(s.cpu_use_pct, 100.0 * 0.006 / 10 / 0.001 - 1e-9);
}

// GIVEN the open-loop hop shortened to 1.5 s, run free and paced (at 1x and at 3x)
TEST(RealtimeRun, PacedRunTakesRealTimeAndLogsTheSameBytes) {
  TempDir dir;
  // (The hop's expectations are of its whole 12 s flight.)
  const std::vector<std::string> base = {"run", "scenarios/open_loop_hop.yaml", "--quiet", "--set", "duration_s=1.5",
                                         "--set", "expect=[]"};
  auto run = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.push_back("--out");
    args.push_back(dir.str(out));
    args.insert(args.end(), extra.begin(), extra.end());
    return quadsim(args);
  };
  ASSERT_EQ(run("free", {}).exit_code, 0);
  auto t0 = Clock::now();
  const Result paced = run("paced", {"--realtime"});
  const double wall_1x = secondsSince(t0);
  ASSERT_EQ(paced.exit_code, 0) << paced.err;
  t0 = Clock::now();
  ASSERT_EQ(run("fast", {"--realtime", "--speed", "3"}).exit_code, 0);
  const double wall_3x = secondsSince(t0);

  // THEN wall time >= sim time / speed, the pacing keys are there, the logs are identical
  EXPECT_GE(wall_1x, 1.5);
  EXPECT_GE(wall_3x, 0.5);
  const auto summary = nlohmann::json::parse(readFile(dir.path() / "paced" / "summary.json"));
  EXPECT_GE(summary["wall_time_s"].get<double>(), 1.5);
  EXPECT_EQ(summary["realtime"], true);
  EXPECT_EQ(summary["speed"], 1.0);
  for (const char* key : {"missed_ticks", "tet_mean_s", "tet_p99_s", "tet_max_s", "cpu_use_pct", "real_time_factor"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_GE(summary["missed_ticks"].get<int>(), 0);
  EXPECT_LE(summary["missed_ticks"].get<int>(), 1500);
  EXPECT_GT(summary["tet_mean_s"].get<double>(), 0);
  EXPECT_LE(summary["tet_p99_s"].get<double>(), summary["tet_max_s"].get<double>());
  EXPECT_LE(summary["real_time_factor"].get<double>(), 1.0 + 1e-3);  // never faster than asked
  const auto fast = nlohmann::json::parse(readFile(dir.path() / "fast" / "summary.json"));
  EXPECT_EQ(fast["speed"], 3.0);
  EXPECT_LE(fast["real_time_factor"].get<double>(), 3.0 + 3e-3);
  for (const char* f : {"log.csv", "events.csv"}) {
    const std::string free = readFile(dir.path() / "free" / f);
    EXPECT_FALSE(free.empty());
    EXPECT_EQ(free, readFile(dir.path() / "paced" / f)) << f;
    EXPECT_EQ(free, readFile(dir.path() / "fast" / f)) << f;
  }
  // A free run has no pacing keys (its summary stays as it was).
  const auto free_summary = nlohmann::json::parse(readFile(dir.path() / "free" / "summary.json"));
  EXPECT_FALSE(free_summary.contains("missed_ticks"));
  // The terminal line of a paced run.
  const Result shown = quadsim({"run", "scenarios/open_loop_hop.yaml", "--set", "duration_s=0.5", "--set",
                                 "expect=[]", "--out", dir.str("shown"), "--realtime", "--speed", "10"});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find("real time x10: "), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find(" of 500 ticks missed their deadline, TET mean "), std::string::npos) << shown.out;
}

TEST(RealtimeRun, SpeedWithoutRealtimeOrNotPositiveIsBadInput) {
  Result r = quadsim({"run", "scenarios/open_loop_hop.yaml", "--speed", "2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--speed: needs --realtime"), std::string::npos) << r.err;
  r = quadsim({"run", "scenarios/open_loop_hop.yaml", "--realtime", "--speed", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--speed: must be positive"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadsim
