// What `quadsim run` leaves in its folder when the run is cut short or reruns there (#12
// items 6-8): an interrupted run writes every output with status interrupted; a shortened
// run says which expectations it did not judge, and --no-expect flies without verdicts; a
// rerun removes the earlier run's outputs and nothing else. Runs the real binary.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/test_support.h"

extern char** environ;

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::quadsim;
using test::readFile;
using test::Result;
using test::TempDir;
using test::writeFile;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

nlohmann::json summaryIn(const fs::path& dir) { return nlohmann::json::parse(readFile(dir / "summary.json")); }

// A hover of 10^5 s: far longer than any test waits, so only a signal ends it early.
const char* kLongHover =
    "name: long\nvehicle: iris\nduration_s: 100000\nlog: {rate_hz: 10}\n"
    "timeline:\n  - {at_s: 0, arm: true}\n  - {at_s: 0.5, takeoff: {altitude_m: 2}}\n"
    "expect:\n  - {metric: crashed, equals: false}\n";

// Starts `quadsim run SCENARIO --quiet --out OUT` and returns its pid.
pid_t startRun(const fs::path& scenario, const fs::path& out) {
  std::vector<std::string> args = {QUADSIM_BINARY, "run", scenario.string(), "--quiet", "--out", out.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, QUADSIM_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

// Waits until the run has written log rows beyond the header (it is flying), counting the
// polls rather than timing them: a loaded machine only makes it take more polls.
bool waitUntilFlying(const fs::path& out) {
  for (int poll = 0; poll < 100000; ++poll) {
    std::error_code ec;
    if (fs::file_size(out / "log.csv.tmp", ec) > 4096 && !ec) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int exitStatus(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(RunInterrupted, SigintFinishesTheTickAndWritesEveryOutput) {
  // Before: the process died at once, leaving events.csv.tmp and a partial log.csv.tmp.
  TempDir dir;
  writeFile(dir.path() / "long.yaml", kLongHover);
  const fs::path out = dir.path() / "out";
  const pid_t pid = startRun(dir.path() / "long.yaml", out);
  ASSERT_TRUE(waitUntilFlying(out));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  EXPECT_EQ(exitStatus(pid), 130);

  const nlohmann::json s = summaryIn(out);
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_EQ(s["exit_code"], 130);
  const double at_s = s["interrupted"]["at_s"].get<double>();
  EXPECT_GT(at_s, 0);
  EXPECT_LT(at_s, 100000);
  EXPECT_EQ(s["sim_time_s"].get<double>(), at_s);
  EXPECT_TRUE(contains(s["interrupted"]["reason"].get<std::string>(), "interrupted by SIGINT at t = "));
  EXPECT_TRUE(s["expectations"].empty());  // not judged
  // The log is complete to the tick reached: one row per 0.1 s from 0.
  const std::string log = readFile(out / "log.csv");
  const size_t rows = static_cast<size_t>(std::count(log.begin(), log.end(), '\n')) - 1;
  EXPECT_EQ(rows, s["log_rows"].get<size_t>());
  EXPECT_EQ(rows, static_cast<size_t>(std::floor(at_s * 10 + 1e-6)) + 1);
  EXPECT_TRUE(contains(readFile(out / "events.csv"), ",stopped,interrupted by SIGINT"));
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(RunInterrupted, SigtermToo) {
  TempDir dir;
  writeFile(dir.path() / "long.yaml", kLongHover);
  const fs::path out = dir.path() / "out";
  const pid_t pid = startRun(dir.path() / "long.yaml", out);
  ASSERT_TRUE(waitUntilFlying(out));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(exitStatus(pid), 143);
  EXPECT_EQ(summaryIn(out)["status"], "interrupted");
}

TEST(RunShortened, AnExpectationWhoseWindowWasNotFlownSaysSo) {
  // Before: "rms_roll_error_deg over [10, 110] s = 0.41, not below ..." or a pass on 20 s of
  // a 100 s window, with the same words as a real verdict.
  TempDir dir;
  const Result r = quadsim({"run", "scenarios/takeoff_hover_land.yaml", "--set", "duration_s=30", "--quiet", "--out",
                            dir.str("short")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err,
                       "rms_roll_error_deg over [10, 110] s is not judged: the run ended at 30 s, before the "
                       "window's end (expected below 0.8; fly the whole window, or run with --no-expect)"))
      << r.err;
  // An expectation over the whole run is judged as usual.
  EXPECT_TRUE(contains(r.err, "final_altitude_m = ")) << r.err;
}

TEST(RunShortened, NoExpectFliesWithoutVerdicts) {
  TempDir dir;
  const Result r = quadsim({"run", "scenarios/takeoff_hover_land.yaml", "--set", "duration_s=30", "--no-expect",
                            "--quiet", "--out", dir.str("short")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = summaryIn(dir.path() / "short");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_TRUE(s["expectations"].empty());
  EXPECT_EQ(s["expectations_skipped"], true);
}

TEST(RunFolder, ARerunRemovesTheEarlierRunsOutputsAndNothingElse) {
  // Before: a rerun without snapshots left the earlier run's crash.png and plots/ beside the
  // new outputs, looking like part of them.
  TempDir dir;
  const fs::path out = dir.path() / "run";
  writeFile(dir.path() / "first.yaml",
            "name: first\nvehicle: iris\nduration_s: 1\ncontroller: {type: open_loop}\n"
            "timeline:\n  - {at_s: 0.5, snapshot: {camera: chase, file: shots/early.png, size: [64, 48]}}\n");
  ASSERT_EQ(quadsim({"run", (dir.path() / "first.yaml").string(), "--quiet", "--out", out.string()}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "shots/early.png"));
  EXPECT_EQ(summaryIn(out)["outputs"],
            nlohmann::json::array({"log.csv", "events.csv", "summary.json", "shots/early.png"}));
  writeFile(out / "plots/altitude.png", "a plot of the first run");
  writeFile(out / "notes.txt", "the user's own file");
  writeFile(out / "events.csv.tmp", "left by a killed write");

  writeFile(dir.path() / "second.yaml", "name: second\nvehicle: iris\nduration_s: 1\ncontroller: {type: open_loop}\n");
  ASSERT_EQ(quadsim({"run", (dir.path() / "second.yaml").string(), "--quiet", "--out", out.string()}).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "shots"));
  EXPECT_FALSE(fs::exists(out / "plots"));
  EXPECT_FALSE(fs::exists(out / "events.csv.tmp"));
  EXPECT_EQ(readFile(out / "notes.txt"), "the user's own file");
  EXPECT_EQ(summaryIn(out)["scenario"], "second");
}

TEST(RunFolder, AnOlderSummaryWithoutAnOutputsListStillNamesItsSnapshots) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  writeFile(out / "summary.json", R"({"scenario": "old", "status": "ok"})");
  writeFile(out / "events.csv", "t_s,kind,detail\n1.000,snapshot,crash.png (chase camera)\n");
  writeFile(out / "crash.png", "old");
  writeFile(out / "other.png", "not quadsim's");
  writeFile(dir.path() / "s.yaml", "name: s\nvehicle: iris\nduration_s: 0.1\ncontroller: {type: open_loop}\n");
  ASSERT_EQ(quadsim({"run", (dir.path() / "s.yaml").string(), "--quiet", "--out", out.string()}).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "crash.png"));
  EXPECT_TRUE(fs::exists(out / "other.png"));
}

}  // namespace
}  // namespace quadsim
