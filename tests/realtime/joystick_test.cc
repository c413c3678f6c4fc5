// Pilot in the loop (realtime/joystick, `quadsim run --joystick`, `quadsim replay-sticks`):
// the axis mapping, js_event records read from a FIFO standing in for /dev/input/jsN, a live
// paced flight driven through it, and that flight re-flown from its log byte for byte.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/joystick.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/core/errors.h"
#include "realtime/joystick.h"
#include "tests/realtime/realtime_test_support.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
using test::Csv;
using test::parseCsv;
using test::quadsim;
using test::readFile;
using test::Result;
using test::TempDir;
using test::writeFile;

std::array<int16_t, 256> axesOf(std::initializer_list<std::pair<int, int16_t>> values) {
  std::array<int16_t, 256> a{};
  for (const auto& [i, v] : values) a[static_cast<size_t>(i)] = v;
  return a;
}

TEST(PilotMapping, FullTravelDeadbandAndInvert) {
  PilotConfig c;  // throttle 2, roll 0, pitch 1, yaw 3, dead-band 0.05
  StickAngles s = sticksFromAxes(c, axesOf({{2, -32767}, {0, 32767}, {1, -32767}}));
  EXPECT_EQ(s.throttle_deg, 0);
  EXPECT_EQ(s.roll_deg, 65);
  EXPECT_EQ(s.pitch_deg, -65);
  EXPECT_EQ(s.yaw_deg, 0);
  s = sticksFromAxes(c, axesOf({{2, 0}, {0, 1000}, {3, 16384}}));
  EXPECT_EQ(s.throttle_deg, 32.5);
  EXPECT_EQ(s.roll_deg, 0);  // 1000 / 32767 = 0.03, inside the dead-band
  // Half stick: (0.5 - 0.05) / 0.95 of 65 deg, to 0.001 deg.
  EXPECT_DOUBLE_EQ(s.yaw_deg, std::round((16384.0 / 32767 - 0.05) / 0.95 * 65 * 1000) / 1000);
  c.invert_roll = true;
  c.invert_throttle = true;
  c.roll_axis = 5;
  c.deadband = 0;
  s = sticksFromAxes(c, axesOf({{2, 32767}, {5, 3277}}));
  EXPECT_EQ(s.throttle_deg, 0);
  EXPECT_DOUBLE_EQ(s.roll_deg, std::round(-3277.0 / 32767 * 65 * 1000) / 1000);
}

void writeEvent(int fd, uint8_t type, uint8_t number, int16_t value, uint32_t time_ms = 0) {
  js_event e{time_ms, value, type, number};
  ASSERT_EQ(write(fd, &e, sizeof(e)), static_cast<ssize_t>(sizeof(e)));
}

TEST(PilotJoystick, ReadsJsEventsFromAFifoEvenSplitAcrossWrites) {
  TempDir dir;
  const std::string fifo = dir.str("js0");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  Joystick js(fifo, PilotConfig{});
  const int w = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  EXPECT_EQ(js.poll().throttle_deg, 0);  // nothing yet: throttle at the bottom
  writeEvent(w, JS_EVENT_AXIS | JS_EVENT_INIT, 2, 0);
  writeEvent(w, JS_EVENT_BUTTON, 0, 1);  // buttons are ignored
  writeEvent(w, JS_EVENT_AXIS, 0, 32767);
  EXPECT_EQ(js.poll(), (StickAngles{32.5, 65, 0, 0}));
  // Half an event, then the rest.
  js_event e{0, -32767, JS_EVENT_AXIS, 1};
  const auto* bytes = reinterpret_cast<const uint8_t*>(&e);
  ASSERT_EQ(write(w, bytes, 3), 3);
  EXPECT_EQ(js.poll().pitch_deg, 0);
  ASSERT_EQ(write(w, bytes + 3, 5), 5);
  EXPECT_EQ(js.poll().pitch_deg, -65);
  EXPECT_EQ(js.events(), 4);
  close(w);
  EXPECT_EQ(js.poll().roll_deg, 65);  // the writer gone: the last values hold
}

TEST(PilotJoystick, MissingDeviceIsAClearRuntimeFailure) {
  try {
    Joystick js("/dev/input/js-no-such", PilotConfig{});
    FAIL() << "opened a missing device";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("no joystick at /dev/input/js-no-such (No such file or directory)"),
              std::string::npos)
        << e.what();
  }
  const Result r = quadsim({"run", "scenarios/rigs/dipo_pilot_sticks.yaml", "--realtime", "--quiet", "--joystick",
                            "/dev/input/js-no-such"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no joystick at /dev/input/js-no-such"), std::string::npos) << r.err;
  const Result free = quadsim({"run", "scenarios/rigs/dipo_pilot_sticks.yaml", "--quiet", "--joystick", "/dev/null"});
  EXPECT_EQ(free.exit_code, 2);
  EXPECT_NE(free.err.find("--joystick: a pilot needs a paced run: add --realtime"), std::string::npos) << free.err;
}

// The Diponegoro rig's vehicle and PD controller, flown by the pilot alone.
const char* kPilotScenario =
    "name: pilot_fifo\n"
    "vehicle: dipo_quad\n"
    "duration_s: 3\n"
    "seed: 5\n"
    "controller: {type: pd}\n"
    "pilot: {axes: {throttle: 2, roll: 0, pitch: 1, yaw: 3}, deadband: 0.05, invert: [pitch]}\n";

TEST(PilotJoystick, LiveFlightIsRecordedAndReFliesByteForByte) {
  // GIVEN a FIFO as the joystick and a 3 s paced run reading it (a write after the run
  // ended must fail the test, not kill it)
  signal(SIGPIPE, SIG_IGN);
  TempDir dir;
  const std::string fifo = dir.str("js0");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  writeFile(dir.path() / "pilot.yaml", kPilotScenario);
  Result live;
  std::thread run([&] {
    live = quadsim({"run", dir.str("pilot.yaml"), "--out", dir.str("live"), "--quiet", "--realtime", "--joystick", fifo});
  });
  // WHEN the "pilot" raises the throttle to 27 deg at once, rolls right after 1 s, centres
  // after 1.5 s (blocking open: returns when quadsim has opened the device)
  const int w = open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(w, 0);
  const auto throttle27 = static_cast<int16_t>(std::lround((27.0 / 65 * 2 - 1) * 32767));
  writeEvent(w, JS_EVENT_AXIS | JS_EVENT_INIT, 2, throttle27);
  writeEvent(w, JS_EVENT_AXIS | JS_EVENT_INIT, 0, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  writeEvent(w, JS_EVENT_AXIS, 0, 16384, 1000);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  writeEvent(w, JS_EVENT_AXIS, 0, 0, 1500);
  run.join();
  close(w);
  ASSERT_EQ(live.exit_code, 0) << live.err;

  // THEN the log holds the sticks the pilot set, and the vehicle flew on them
  const std::string live_log = readFile(dir.path() / "live" / "log.csv");
  const Csv log = parseCsv(live_log);
  const double half_roll = std::round((16384.0 / 32767 - 0.05) / 0.95 * 65 * 1000) / 1000;
  bool saw_throttle = false, saw_roll = false;
  double max_z = 0, max_roll = 0;
  for (size_t i = 0; i < log.rows.size(); ++i) {
    if (std::abs(log.at(i, "stick_throttle_deg") - 26.999) < 2e-3) saw_throttle = true;
    if (log.at(i, "stick_roll_deg") == half_roll) saw_roll = true;
    max_z = std::max(max_z, log.at(i, "pos_z_m"));
    max_roll = std::max(max_roll, log.at(i, "roll_deg"));
  }
  EXPECT_TRUE(saw_throttle);
  EXPECT_TRUE(saw_roll);
  EXPECT_GT(max_z, 0.3);        // the throttle stick commands 2 m
  EXPECT_GT(max_roll, 3.0);     // half roll stick commands about 9.5 deg
  const auto summary = nlohmann::json::parse(readFile(dir.path() / "live" / "summary.json"));
  EXPECT_EQ(summary["pilot_events"], 4);
  EXPECT_EQ(summary["pilot_device"], fifo);

  // AND the scenario made from the log re-flies it (free run, no joystick) to the same bytes
  Result r = quadsim({"replay-sticks", dir.str("live/log.csv"), "--out", dir.str("again.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = quadsim({"run", dir.str("again.yaml"), "--out", dir.str("again"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err << readFile(dir.path() / "again.yaml");
  EXPECT_EQ(readFile(dir.path() / "again" / "log.csv"), live_log);
  EXPECT_EQ(readFile(dir.path() / "again" / "events.csv"), readFile(dir.path() / "live" / "events.csv"));
}

TEST(PilotReplay, ScriptedSticksComeBackAsTheSameTimeline) {
  // The shipped stick scenario, shortened, re-flown from its own log.
  TempDir dir;
  Result r = quadsim({"run", "scenarios/rigs/dipo_pilot_sticks.yaml", "--out", dir.str("a"), "--quiet", "--set",
                      "duration_s=16", "--set", "expect=[]"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = quadsim({"replay-sticks", dir.str("a/log.csv"), "--out", dir.str("b.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = quadsim({"run", dir.str("b.yaml"), "--out", dir.str("b"), "--quiet", "--set", "duration_s=16", "--set", "expect=[]"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(dir.path() / "b" / "log.csv"), readFile(dir.path() / "a" / "log.csv"));
  EXPECT_EQ(readFile(dir.path() / "b" / "events.csv"), readFile(dir.path() / "a" / "events.csv"));
  // A log without stick columns says so.
  ASSERT_EQ(quadsim({"run", "scenarios/open_loop_hop.yaml", "--out", dir.str("hop"), "--quiet", "--set", "duration_s=1",
                     "--set", "expect=[]"}).exit_code, 0);
  r = quadsim({"replay-sticks", dir.str("hop/log.csv"), "--out", dir.str("c.yaml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stick_throttle_deg: log.csv has no such column"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadsim
