// Snapshots from scenarios (render/snapshot.h through `quadsim run`): files in the run
// folder, a stopped rotor that stays put while the others turn, rendering that never
// changes the log, identical bytes on a rerun, no GL at all in a run without snapshots.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/camera.h"
#include "render/model.h"
#include "render/png_writer.h"
#include "tests/render/render_env.h"
#include "tests/test_support.h"
#include "vehicles/vehicle_file.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::quadsim;
using test::readFile;
using test::TempDir;
using test::writeFile;

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new test::RenderEnvironment);

constexpr const char* kFixture = "tests/render/data/motor_off_on_ground.yaml";

std::string source(const std::string& rel) { return test::sourcePath(rel); }

// Drops every timeline line holding a snapshot.
std::string withoutSnapshots(const std::string& yaml) {
  std::istringstream in(yaml);
  std::string out, line;
  while (std::getline(in, line))
    if (line.find("snapshot:") == std::string::npos) out.append(line).append("\n");
  return out;
}

// The log.csv row whose time is t_s (first column, 3 decimals).
std::vector<double> logRow(const std::string& csv, double t_s) {
  for (const std::vector<double>& row : test::parseCsv(csv).rows)
    if (!row.empty() && std::abs(row[0] - t_s) < 1e-9) return row;
  return {};
}

TEST(Snapshot, FailedRotorStandsStillWhileTheOthersTurn) {
  TempDir dir;
  const test::Result r = quadsim({"run", kFixture, "--quiet", "--out", dir.str("run")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image a = readPng(dir.str("run/a.png"));
  const Image b = readPng(dir.str("run/b.png"));
  ASSERT_EQ(a.width, 640);
  ASSERT_EQ(a.height, 480);
  // Pose the same camera as the runner from the logged state, project each hub.
  const std::string log = readFile(dir.path() / "run" / "log.csv");
  const std::vector<double> row = logRow(log, 1.2);
  ASSERT_GE(row.size(), 10u);
  const std::vector<double> later = logRow(log, 1.51);
  ASSERT_GE(later.size(), 10u);
  // The vehicle rests on the ground: it creeps by well under a millimetre, ~0.01 pixel.
  EXPECT_LT(std::hypot(later[1] - row[1], later[2] - row[2]), 1e-4);
  EXPECT_EQ(later[9], row[9]) << "no yaw (the reactive torques cancel)";
  const VehicleConfig v = loadVehicleFile(source("vehicles/iris.yaml"));
  const Model model = Model::load(v);
  CameraConfig overhead;  // as in the fixture
  overhead.kind = CameraKind::kFixed;
  overhead.position_m = Eigen::Vector3d(0, -0.2, 2.5);
  const Eigen::Vector3d p(row[1], row[2], row[3]);
  const Eigen::Quaterniond q =
      Eigen::AngleAxisd(row[9] * M_PI / 180, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(row[8] * M_PI / 180, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(row[7] * M_PI / 180, Eigen::Vector3d::UnitX());
  const CameraView view = poseCamera(overhead, p, q, model.radius_m(), 640, 480);
  const double px_per_m =
      (*view.project(p + Eigen::Vector3d(0.1, 0, 0)) - *view.project(p)).norm() / 0.1;
  const double window = 0.8 * 0.12 * px_per_m;  // most of a propeller's radius
  for (size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("rotor " + std::to_string(i));
    const Eigen::Vector2d hub = *view.project(p + q * v.rotors[i].p_BR_B);
    int changed = 0, total = 0;
    for (int y = static_cast<int>(hub.y() - window); y <= hub.y() + window; ++y)
      for (int x = static_cast<int>(hub.x() - window); x <= hub.x() + window; ++x) {
        if ((Eigen::Vector2d(x, y) - hub).norm() > window) continue;
        ++total;
        changed += std::memcmp(a.at(x, y), b.at(x, y), 3) != 0;
      }
    ASSERT_GT(total, 100);
    if (i == 2) {
      // Identical but for a few antialiased edge samples the creep may flip.
      EXPECT_LE(changed, total / 100) << "motor 2 is off: its rotor has stopped";
    } else {
      EXPECT_GT(changed, total / 10) << "a spinning rotor is at another angle 0.31 s later";
    }
  }
}

TEST(Snapshot, LogIsByteIdenticalWithAndWithoutSnapshots) {
  TempDir dir;
  writeFile(dir.path() / "plain.yaml",
            withoutSnapshots(readFile(source(kFixture))));
  ASSERT_EQ(quadsim({"run", kFixture, "--quiet", "--out", dir.str("with")}).exit_code, 0);
  ASSERT_EQ(quadsim({"run", dir.str("plain.yaml"), "--quiet", "--out", dir.str("without")}).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir.path() / "with" / "a.png"));
  EXPECT_FALSE(fs::exists(dir.path() / "without" / "a.png"));
  EXPECT_EQ(readFile(dir.path() / "with" / "log.csv"), readFile(dir.path() / "without" / "log.csv"));
}

TEST(Snapshot, DemoHoverSnapshotAndUnchangedLog) {
  // The `make demo` scenario with its hover snapshot (timeline[3], 60 s) moved to 9 s, where
  // it already hovers, and cut short after it (the full demo is a scenario test case).
  TempDir dir;
  const std::string demo = source("scenarios/takeoff_hover_land.yaml");
  writeFile(dir.path() / "plain.yaml", withoutSnapshots(readFile(demo)));
  const test::Result r = quadsim({"run", demo, "--quiet", "--set", "duration_s=9.5", "--set", "expect=[]",
                                  "--set", "timeline[3].at_s=9", "--out", dir.str("with")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(quadsim({"run", dir.str("plain.yaml"), "--quiet", "--set", "duration_s=9.5", "--set",
                     "expect=[]", "--out", dir.str("without")}).exit_code, 0);
  const Image hover = readPng(dir.str("with/hover.png"));
  EXPECT_EQ(hover.width, 800);
  EXPECT_EQ(hover.height, 600);
  EXPECT_TRUE(fs::exists(dir.path() / "with" / "takeoff.png"));
  EXPECT_EQ(readFile(dir.path() / "with" / "log.csv"), readFile(dir.path() / "without" / "log.csv"));
  const std::string events = readFile(dir.path() / "with" / "events.csv");
  EXPECT_NE(events.find("9.000,snapshot,hover.png (chase camera)"), std::string::npos) << events;
}

TEST(Snapshot, RerunGivesIdenticalPngBytes) {
  TempDir dir;
  ASSERT_EQ(quadsim({"run", kFixture, "--quiet", "--out", dir.str("one")}).exit_code, 0);
  ASSERT_EQ(quadsim({"run", kFixture, "--quiet", "--out", dir.str("two")}).exit_code, 0);
  for (const char* f : {"a.png", "b.png", "fault.png"}) {
    SCOPED_TRACE(f);
    const std::string one = readFile(dir.path() / "one" / f);
    EXPECT_GT(one.size(), 1000u);
    EXPECT_EQ(one, readFile(dir.path() / "two" / f));
  }
}

TEST(Snapshot, AfterEventTriggerFiresOnTheTickAfterTheFault) {
  TempDir dir;
  ASSERT_EQ(quadsim({"run", kFixture, "--quiet", "--out", dir.str("run")}).exit_code, 0);
  const std::string events = readFile(dir.path() / "run" / "events.csv");
  EXPECT_NE(events.find("0.501,snapshot,fault.png (chase camera)"), std::string::npos) << events;
}

TEST(Snapshot, RunWithoutSnapshotsNeverTouchesGl) {
  // Mesa told to offer GL 3.2 cannot make the 3.3 core context the renderer needs: a run
  // without snapshots must not notice, while a run with them fails cleanly (exit 3 and the
  // reason, not a crash), so the variable really reaches Mesa.
  TempDir dir;
  writeFile(dir.path() / "plain.yaml", withoutSnapshots(readFile(source(kFixture))));
  setenv("MESA_GL_VERSION_OVERRIDE", "3.2", 1);
  const test::Result plain = quadsim({"run", dir.str("plain.yaml"), "--quiet", "--out", dir.str("a")});
  const test::Result with = quadsim({"run", kFixture, "--quiet", "--out", dir.str("b")});
  unsetenv("MESA_GL_VERSION_OVERRIDE");
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(with.exit_code, 3);
  EXPECT_NE(with.err.find(": snapshot "), std::string::npos) << with.err;
  EXPECT_NE(with.err.find("OSMesa could not create an OpenGL 3.3 core context"), std::string::npos) << with.err;
  // The flight itself is not lost: log, events (with the failure) and summary are written.
  EXPECT_EQ(readFile(dir.path() / "b" / "log.csv"), readFile(dir.path() / "a" / "log.csv"));
  EXPECT_NE(readFile(dir.path() / "b" / "events.csv").find(",snapshot_failed,"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.path() / "b" / "summary.json"));
}

TEST(Snapshot, RendererIsAPluginOpenedOnlyForSnapshots) {
  // quadsim itself links no GL, model or font library (render/render_plugin.h: they would
  // cost every process, campaign children too, ~0.1 s and ~50 MB at start-up)...
  const std::string ldd = "ldd " + test::shellQuote(QUADSIM_BINARY) + " | grep -E -c 'OSMesa|LLVM|assimp|freetype'";
  FILE* pipe = popen(ldd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char count[16] = {};
  ASSERT_NE(std::fgets(count, sizeof count, pipe), nullptr);
  pclose(pipe);
  EXPECT_STREQ(count, "0\n");
  // ...and opens the plugin only when a run asks for a snapshot: without one, a run needs
  // no plugin at all; with one, a missing plugin is a runtime failure naming the path.
  TempDir dir;
  writeFile(dir.path() / "plain.yaml", withoutSnapshots(readFile(source(kFixture))));
  const std::string missing = dir.str("nowhere/libquadsim_render.so");
  setenv("QUADSIM_RENDER_PLUGIN", missing.c_str(), 1);
  const test::Result plain = quadsim({"run", dir.str("plain.yaml"), "--quiet", "--out", dir.str("a")});
  const test::Result with = quadsim({"run", kFixture, "--quiet", "--out", dir.str("b")});
  unsetenv("QUADSIM_RENDER_PLUGIN");
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(with.exit_code, 3);
  EXPECT_EQ(with.err, "quadsim run: cannot load the renderer (libquadsim_render.so); tried:\n  " + missing +
                          ": no such file\n");
  // A library that is not the renderer (here zlib) is refused, not called.
  const std::string zlib = "/lib/x86_64-linux-gnu/libz.so.1";
  setenv("QUADSIM_RENDER_PLUGIN", zlib.c_str(), 1);
  const test::Result other = quadsim({"run", kFixture, "--quiet", "--out", dir.str("c")});
  unsetenv("QUADSIM_RENDER_PLUGIN");
  EXPECT_EQ(other.exit_code, 3);
  EXPECT_EQ(other.err, "quadsim run: cannot load the renderer (libquadsim_render.so); tried:\n  " + zlib +
                           ": not a quadsim renderer plugin\n");
}

constexpr const char* kObstacleFixture = "tests/render/data/obstacle_crash.yaml";

// The fixture's crash camera.
CameraConfig fixtureCamera() {
  CameraConfig cam;
  cam.kind = CameraKind::kFixed;
  cam.position_m = Eigen::Vector3d(2.5, -6.5, 3);
  cam.target_m = Eigen::Vector3d(3.8, 0, 1.2);
  return cam;
}

// The obstacles' colour under the sun: red above green above blue, neither grass nor sky.
bool isBox(const uint8_t* p) { return p[0] > p[1] + 10 && p[1] > p[2] + 5; }

TEST(Snapshot, CrashIntoABoxShowsTheBoxAndIsMarked) {
  TempDir dir;
  const test::Result r = quadsim({"run", kObstacleFixture, "--quiet", "--out", dir.str("run")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The crash snapshot fires in the crash's tick.
  const std::string events = readFile(dir.path() / "run" / "events.csv");
  const size_t crash = events.find(",crash,");
  ASSERT_NE(crash, std::string::npos) << events;
  const std::string t_crash = events.substr(events.rfind('\n', crash) + 1, crash - events.rfind('\n', crash) - 1);
  EXPECT_NE(events.find(t_crash + ",snapshot,crash.png (fixed camera)"), std::string::npos) << events;
  const Image img = readPng(dir.str("run/crash.png"));
  ASSERT_EQ(img.width, 640);
  // The box is drawn where its south and west faces project (the camera has a target: it does not
  // depend on the vehicle's pose).
  const CameraView view = poseCamera(fixtureCamera(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0.3,
                                     640, 480);
  for (const Eigen::Vector3d& on_face : {Eigen::Vector3d(4, -1.5, 1.0), Eigen::Vector3d(4.3, -1.5, 2.5), Eigen::Vector3d(3.5, -1.2, 0.6)}) {
    const Eigen::Vector2d px = *view.project(on_face);
    SCOPED_TRACE(px.transpose());
    EXPECT_TRUE(isBox(img.at(static_cast<int>(px.x()), static_cast<int>(px.y()))));
  }
  // Its shadow darkens the ground east of it: sunlight (0.3, 0.2, -1) casts the east face's
  // top edge (x 4.5, y -1.5 .. 1.5, z 3) 0.9 m east and 0.6 m north, so (5.2, -0.6) is in
  // shadow and (5.2, -2.5), south of it on a checker cell of the same shade, in the sun.
  const auto pixel = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector2d px = *view.project(p_W);
    const uint8_t* p = img.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
    return p[0] + p[1] + p[2];
  };
  EXPECT_LT(pixel({5.2, -0.6, 0}) + 60, pixel({5.2, -2.5, 0}));
  // The crash mark: a red band across the bottom row.
  int red = 0;
  for (int x = 0; x < 640; ++x) red += img.at(x, 479)[0] > 150 && img.at(x, 479)[1] < 80 && img.at(x, 479)[2] < 80;
  EXPECT_GT(red, 600);
  // summary.json carries the box for `quadsim render`, with the scenario's keys.
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir.path() / "run" / "summary.json"));
  EXPECT_EQ(summary["world"]["obstacles"], nlohmann::json::parse(
                                               R"([{"box_m": [1, 3, 3], "position_m": [4, 0, 1.5], "yaw_deg": 0}])"));
}

// ------------------------------------------------------------------------------ bad input

std::string runError(const std::string& timeline_line, const std::string& vehicle = "iris") {
  TempDir dir;
  writeFile(dir.path() / "x.yaml",
            "name: x\nvehicle: " + vehicle + "\nduration_s: 0.1\ncontroller: {type: open_loop}\n"
            "timeline:\n" + timeline_line + "\n");
  const test::Result r = quadsim({"run", dir.str("x.yaml"), "--quiet", "--out", dir.str("out")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  std::string err = r.err;
  const std::string path = dir.str("x.yaml");
  for (size_t at; (at = err.find(path)) != std::string::npos;) err.replace(at, path.size(), "x.yaml");
  return err;
}

TEST(SnapshotBadInput, KeysAreCheckedWithFileLineAndKey) {
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.jpg}}"),
            "x.yaml:6: timeline[0].snapshot.file: expected a .png file name, got \"a.jpg\"\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: ../a.png}}"),
            "x.yaml:6: timeline[0].snapshot.file: must stay inside the run folder, got \"../a.png\"\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png, camera: orbit}}"),
            "x.yaml:6: timeline[0].snapshot.camera: unknown camera \"orbit\" (available: chase, "
            "fixed, top, fpv)\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png, size: [640]}}"),
            "x.yaml:6: timeline[0].snapshot.size: expected [width, height] in pixels\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png, size: [640, 9000]}}"),
            "x.yaml:6: timeline[0].snapshot.size[1]: must be within [16, 4096], got 9000\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png, zoom: 2}}"),
            "x.yaml:6: timeline[0].snapshot.zoom: unknown key (allowed: camera, file, size, trail, "
            "overlay, shadow)\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png}}\n  - {at_s: 0.05, snapshot: {file: a.png}}"),
            "x.yaml:7: timeline[1].snapshot.file: already written by timeline[0] (x.yaml:6)\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: a.png}}\n  - {at_s: 0.05, snapshot: {file: ./a.png}}"),
            "x.yaml:7: timeline[1].snapshot.file: already written by timeline[0] (x.yaml:6)\n");
  EXPECT_EQ(runError("  - {at_s: 0, snapshot: {file: b.png}}\n  - {at_s: 0.05, snapshot: {file: b.png/c.png}}"),
            "x.yaml:7: timeline[1].snapshot.file: \"b.png/c.png\" and \"b.png\" of timeline[0] (x.yaml:6): "
            "one would be a folder of the other\n");
}

TEST(SnapshotBadInput, BrokenModelIsExitTwoNamingThePathAndAssimpsReason) {
  TempDir dir;
  std::string vehicle = readFile(source("vehicles/iris.yaml"));
  vehicle = vehicle.substr(0, vehicle.find("\nmodel:")) + "\nmodel: {file: " + source("tests/render/data/broken.ac") + "}\n";
  writeFile(dir.path() / "v.yaml", vehicle);
  writeFile(dir.path() / "x.yaml", "name: x\nvehicle: v.yaml\nduration_s: 0.1\ncontroller: {type: open_loop}\n"
                                   "timeline:\n  - {at_s: 0, snapshot: {file: a.png}}\n");
  const test::Result r = quadsim({"run", dir.str("x.yaml"), "--quiet", "--out", dir.str("out")});
  EXPECT_EQ(r.exit_code, 2);
  // The scenario's vehicle line is the culprit; the model file and assimp's reason follow.
  const std::string expected = dir.str("x.yaml") + ":2: vehicle: the snapshots cannot draw iris: " +
                               source("tests/render/data/broken.ac") + ": model: assimp cannot read it: ";
  EXPECT_EQ(r.err.rfind(expected, 0), 0u) << r.err;
  EXPECT_GT(r.err.size(), expected.size() + 5);
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "refused before the run made its folder";
  // quadsim check reads the model too, and refuses the file with the same line.
  const test::Result check = quadsim({"check", dir.str("x.yaml")});
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_EQ(check.out.rfind("bad " + expected, 0), 0u) << check.out;
  // Without a snapshot the model is never read and the run is fine.
  writeFile(dir.path() / "y.yaml", "name: y\nvehicle: v.yaml\nduration_s: 0.1\ncontroller: {type: open_loop}\n");
  EXPECT_EQ(quadsim({"run", dir.str("y.yaml"), "--quiet", "--out", dir.str("out2")}).exit_code, 0);
}

}  // namespace
}  // namespace quadsim
