// controller: {type: ardupilot, ...} as the scenario reader sees it (the refusals are in the
// bad-input corpus, tests/app/data/bad/ardupilot_*.yaml).
#include <gtest/gtest.h>

#include <cstdlib>

#include "app/scenario/scenario.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {

TEST(ArduPilotConfig, TheGroundScenarioReadsWithItsPortsAndTheDefaultChannels) {
  ::unsetenv("QUADSIM_ARDUPILOT_DIR");
  const ScenarioConfig s = loadScenario(test::sourcePath("tests/autopilot/ardupilot_ground.yaml"),
                                        {"controller.instance=3"});
  ASSERT_EQ(s.controller, ControllerType::kArduPilot);
  EXPECT_EQ(s.ardupilot.instance, 3);
  EXPECT_EQ(s.ardupilot.physicsPort(), 9032);
  EXPECT_EQ(s.ardupilot.mavlinkPort(), 5790);
  EXPECT_EQ(s.ardupilot.rate_hz, 1200);
  EXPECT_EQ(s.world.rate_hz, 1200);
  EXPECT_EQ(s.ardupilot.channels, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(s.ardupilot.speedup, 10);
  EXPECT_EQ(s.ardupilot.firmware, "");  // nobody asked quadsim to start SITL
}

TEST(ArduPilotConfig, QuadsimArdupilotDirNamesTheFirmwareWhenTheFileDoesNot) {
  // A stand-in "arducopter": any executable file will do for the reader.
  test::TempDir dir;
  test::writeFile(dir.str("arducopter"), "#!/bin/sh\n");
  ASSERT_EQ(std::system(("chmod +x " + test::shellQuote(dir.str("arducopter"))).c_str()), 0);
  ::setenv("QUADSIM_ARDUPILOT_DIR", dir.path().string().c_str(), 1);
  const ScenarioConfig s = loadScenario(test::sourcePath("tests/autopilot/ardupilot_ground.yaml"));
  ::unsetenv("QUADSIM_ARDUPILOT_DIR");
  EXPECT_EQ(s.ardupilot.firmware, dir.path().string() + "/arducopter");
}

TEST(ArduPilotConfig, TheFlightScenarioReadsItsTimelineForTheAutopilot) {
  ::unsetenv("QUADSIM_ARDUPILOT_DIR");
  const ScenarioConfig s = loadScenario(test::sourcePath("scenarios/ardupilot/takeoff_hover_land.yaml"),
                                        {"controller.params={SIM_GPS_DISABLE: 1, DISARM_DELAY: 5}",
                                         "controller.ready_timeout_s=90"});
  EXPECT_TRUE(s.ardupilot.gcs);
  EXPECT_EQ(s.ardupilot.ready_timeout_s, 90);
  EXPECT_EQ(s.ardupilot.params, (std::vector<std::pair<std::string, double>>{{"SIM_GPS_DISABLE", 1}, {"DISARM_DELAY", 5}}));
  ASSERT_EQ(s.timeline.size(), 4u);
  EXPECT_EQ(s.timeline[0].command.kind, Command::Kind::kMode);
  EXPECT_EQ(s.timeline[0].command.mode, "GUIDED");
  EXPECT_EQ(s.timeline[1].command.kind, Command::Kind::kArm);
  EXPECT_EQ(s.timeline[2].when->after_event, "autopilot_armed");
  EXPECT_EQ(s.timeline[3].when->delay_s, 15);
  EXPECT_EQ(s.timeline[3].command.kind, Command::Kind::kLand);
}

}  // namespace
}  // namespace quadsim
