// What `quadsim render` reads from a run's summary.json (render/run_summary.h): the vehicle,
// the obstacles with the scenario's keys (degrees to radians), the crash; nothing when there
// is no summary; the key and the file named when one is malformed.
#include "render/run_summary.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/errors.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
using test::TempDir;
using test::writeFile;

TEST(RunSummary, ReadsVehicleObstaclesAndCrash) {
  TempDir dir;
  writeFile(dir.path() / "summary.json", R"json({
    "vehicle": "iris", "vehicle_file": "/data/vehicles/iris.yaml",
    "world": {"obstacles": [{"box_m": [1, 3, 3], "position_m": [4, 0, 1.5], "yaw_deg": 90},
                            {"box_m": [0.5, 0.5, 0.5], "position_m": [-1, 2, 0.25], "yaw_deg": 0}]},
    "crash": {"t_s": 2.345, "reason": "impact at 4.9 m/s (limit 3)", "impact_speed_mps": 4.9}})json");
  const std::optional<RunSummary> s = readRunSummary(dir.str("log.csv"));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->path, dir.str("summary.json"));
  EXPECT_EQ(s->vehicle, "iris");
  EXPECT_EQ(s->vehicle_file, "/data/vehicles/iris.yaml");
  ASSERT_EQ(s->scene.obstacles.size(), 2u);
  EXPECT_EQ(s->scene.obstacles[0].size_m, Eigen::Vector3d(1, 3, 3));
  EXPECT_EQ(s->scene.obstacles[0].p_WO, Eigen::Vector3d(4, 0, 1.5));
  EXPECT_NEAR(s->scene.obstacles[0].yaw_rad, M_PI / 2, 1e-15);
  EXPECT_EQ(s->scene.obstacles[1].p_WO, Eigen::Vector3d(-1, 2, 0.25));
  ASSERT_TRUE(s->crash.has_value());
  EXPECT_EQ(s->crash->t_s, 2.345);
  EXPECT_EQ(s->crash->reason, "impact at 4.9 m/s (limit 3)");
}

TEST(RunSummary, OlderRunsAndRunsWithoutACrashHaveNeither) {
  TempDir dir;
  EXPECT_FALSE(readRunSummary(dir.str("log.csv")).has_value()) << "no summary.json: nothing";
  writeFile(dir.path() / "summary.json", R"({"vehicle": "iris", "vehicle_file": "v.yaml", "crash": null})");
  const std::optional<RunSummary> s = readRunSummary(dir.str("log.csv"));
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(s->scene.obstacles.empty());
  EXPECT_FALSE(s->crash.has_value());
}

// The message readRunSummary throws for a summary.json with `text`, the folder cut off.
std::string problem(const std::string& text) {
  TempDir dir;
  writeFile(dir.path() / "summary.json", text);
  try {
    readRunSummary(dir.str("log.csv"));
  } catch (const InputError& e) {
    std::string m = e.what();
    return m.substr(dir.str("").size());
  }
  return "no error";
}

TEST(RunSummary, MalformedKeysAreNamed) {
  const std::string v = R"("vehicle": "iris", "vehicle_file": "v.yaml")";
  EXPECT_EQ(problem("{"), "summary.json: not valid JSON");
  EXPECT_EQ(problem("[1]"), "summary.json: expected a JSON object");
  EXPECT_EQ(problem(R"({"vehicle_file": "v.yaml"})"), "summary.json: vehicle: missing");
  EXPECT_EQ(problem(R"({"vehicle": 3, "vehicle_file": "v.yaml"})"), "summary.json: vehicle: expected a name, got 3");
  EXPECT_EQ(problem("{" + v + R"(, "world": {"obstacles": [{"box_m": [1, 2], "position_m": [0, 0, 0], "yaw_deg": 0}]}})"),
            "summary.json: world.obstacles[0].box_m: expected [x, y, z], got [1,2]");
  EXPECT_EQ(problem("{" + v + R"(, "world": {"obstacles": [{"box_m": [1, 0, 1], "position_m": [0, 0, 0], "yaw_deg": 0}]}})"),
            "summary.json: world.obstacles[0].box_m: edge lengths must be positive");
  EXPECT_EQ(problem("{" + v + R"(, "world": {"obstacles": [{"box_m": [1, 1, 1], "position_m": [0, 0, 0]}]}})"),
            "summary.json: world.obstacles[0].yaw_deg: missing");
  EXPECT_EQ(problem("{" + v + R"(, "crash": {"t_s": 1}})"),
            "summary.json: crash.reason: missing");
}

}  // namespace
}  // namespace quadsim
