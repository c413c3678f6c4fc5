// The FlightGear aircraft in flightgear/quadsim/ (written by tools/make_fg_aircraft.py):
// one per vehicle with a model, loadable by FlightGear 2020.3 and animated from the
// native-fdm packet quadsim sends. The checks live in fg_aircraft_check.*; here they run on
// the shipped folder, on copies broken on purpose, and against the generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "tests/realtime/fg_aircraft_check.h"
#include "tests/test_support.h"
#include "vehicles/vehicle_file.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::aircraftProblems;
using test::readFile;
using test::shellQuote;
using test::TempDir;
using test::writeFile;

const fs::path kSource = QUADSIM_SOURCE_DIR;
const fs::path kAircraft = kSource / "flightgear" / "quadsim";

VehicleConfig vehicle(const std::string& name) {
  return loadVehicleFile((kSource / "vehicles" / (name + ".yaml")).string());
}

std::string lines(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += s + "\n";
  return out;
}

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

// Replaces the first `from` in a file (which must hold it).
void edit(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = readFile(file);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << file << " has no " << from;
  text.replace(at, from.size(), to);
  writeFile(file, text);
}

// Every file under `root`, by relative path, with its bytes.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = readFile(e.path());
  return out;
}

TEST(FlightGearAircraft, EveryVehicleWithAModelHasOneFlightGearShowsAsQuadsimFliesIt) {
  const nlohmann::json xml = test::readXmlFolder(kAircraft);
  int checked = 0;
  for (const std::string& name : listVehicles()) {
    const VehicleConfig v = vehicle(name);
    if (v.model.path.empty()) continue;
    SCOPED_TRACE(name);
    ++checked;
    const std::vector<std::string> problems = aircraftProblems(kAircraft, xml, v, kSource / "assets");
    EXPECT_TRUE(problems.empty()) << lines(problems);
  }
  EXPECT_GE(checked, 5);  // iris, hexa, crazyflie, fg_quad, dipo_quad
  // And no aircraft is left over from a vehicle that is gone.
  for (const auto& e : fs::directory_iterator(kAircraft)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("quadsim-", 0) != 0 || !f.ends_with("-set.xml")) continue;
    const std::string name = f.substr(8, f.size() - 8 - 8);
    EXPECT_TRUE(fs::exists(kSource / "vehicles" / (name + ".yaml"))) << f << " has no vehicles/" << name << ".yaml";
  }
}

TEST(FlightGearAircraft, FolderIsWhatTheGeneratorWrites) {
  // GIVEN the generator run into an empty folder
  TempDir dir;
  std::string cmd = "python3 ";
  cmd.append(shellQuote((kSource / "tools" / "make_fg_aircraft.py").string()))
      .append(" --out ")
      .append(shellQuote(dir.str("quadsim")));
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // THEN it writes the committed files, byte for byte (rerun it after changing assets/ or
  // a vehicle's rotors, and commit the result)
  const auto fresh = tree(dir.path() / "quadsim"), shipped = tree(kAircraft);
  for (const auto& [file, bytes] : fresh) {
    ASSERT_TRUE(shipped.count(file)) << file << " is not in flightgear/quadsim/";
    EXPECT_TRUE(shipped.at(file) == bytes)
        << "flightgear/quadsim/" << file << " differs from what the generator writes";
  }
  for (const auto& [file, bytes] : shipped)
    EXPECT_TRUE(fresh.count(file)) << file << " is not written by the generator";
}

TEST(FlightGearAircraft, OffsetsRotationIsTheMatrixFlightGearBuilt) {
  // GIVEN the matrix FlightGear 2020.3.16 built from iris.xml's <offsets> (roll -90,
  // heading 180), as its <debug-outfile> wrote it: OSG's row-vector convention, v' = v M
  Eigen::Matrix3d osg_rows;
  osg_rows << -1, -8.74228e-08, 0,    //
      -3.82137e-15, 4.37114e-08, -1,  //
      8.74228e-08, -1, -4.37114e-08;
  // THEN our reading of the offsets is its transpose, and a flipped roll is not
  EXPECT_TRUE(test::offsetsRotation(0, -90, 180).isApprox(osg_rows.transpose(), 1e-6));
  EXPECT_FALSE(test::offsetsRotation(0, 90, 180).isApprox(osg_rows.transpose(), 1e-6));
  // AND with SimGear's AC3D reading, FLU lands on FlightGear's aft-right-up
  const Eigen::Matrix3d R = test::offsetsRotation(0, -90, 180) * test::acToModelRotation();
  EXPECT_TRUE(R.isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix(), 1e-12)) << R;
}

TEST(FlightGearAircraft, AcReaderFindsTheNamedObjects) {
  // quadrotor.ac: body, then arm, motor, rotor per channel, then legs (tools/make_models.py)
  const auto objects = test::readAcObjects(kSource / "assets" / "quadrotor.ac");
  ASSERT_EQ(objects.size(), 14u);
  EXPECT_EQ(objects.front().name, "body");
  EXPECT_EQ(objects[3].name, "rotor1");
  EXPECT_EQ(objects.back().name, "legs");
  // rotor1 spins about its hub over iris.yaml's rotor 0, 5 % of the 0.12 m radius higher
  EXPECT_TRUE(objects[3].box.center().isApprox(Eigen::Vector3d(0.13, -0.22, 0.023 + 0.006), 1e-9))
      << objects[3].box.center().transpose();
}

TEST(FlightGearAircraft, BrokenAircraftAreNamedWithTheirProblem) {
  // GIVEN a copy of the folder with one mistake per aircraft
  TempDir dir;
  const fs::path q = dir.path() / "quadsim";
  fs::copy(kAircraft, q, fs::copy_options::recursive);
  edit(q / "quadsim-hexa-set.xml", "<PropertyList>", "<PropertyList><!-- a -- b -->");
  edit(q / "Models/iris.xml", "<object-name>rotor3</object-name>", "<object-name>rotor9</object-name>");
  edit(q / "Models/iris.xml", "<roll-deg>-90</roll-deg>", "<roll-deg>90</roll-deg>");
  edit(q / "Models/fg_quad.xml", "/engines/engine[1]/rpm", "/engines/engine[4]/rpm");
  edit(q / "Models/dipo_quad.xml", "<factor>-1</factor>", "<factor>1</factor>");  // rotor1, cw
  edit(q / "quadsim-crazyflie-set.xml", "<internal type=\"bool\">true</internal>",
       "<internal type=\"bool\">false</internal>");
  edit(q / "quadsim-crazyflie-set.xml", "<density-ppg type=\"double\">6</density-ppg></tank>\n    </fuel>",
       "</tank>\n    </fuel>");  // tank 3
  writeFile(q / "Models/crazyflie.ac", readFile(q / "Models/crazyflie.ac") + "\n");
  const fs::path assets = kSource / "assets";
  const nlohmann::json xml = test::readXmlFolder(q);

  // THEN each is named, with the file and the key
  auto hexa = aircraftProblems(q, xml, vehicle("hexa"), assets);
  EXPECT_TRUE(mentions(hexa, "quadsim-hexa-set.xml: line 4, column 23: not well-formed (invalid token)"))
      << lines(hexa);
  auto iris = aircraftProblems(q, xml, vehicle("iris"), assets);
  EXPECT_TRUE(mentions(iris, "Models/iris.xml: animation[2]: object-name rotor9: no such object in quadrotor.ac"))
      << lines(iris);
  EXPECT_TRUE(mentions(iris, "Models/iris.xml: rotor3: 0 spin animations, expected 1")) << lines(iris);
  EXPECT_TRUE(mentions(iris,
                       "Models/iris.xml: offsets: body up ends up along (0, 0, -1) of FlightGear's aircraft "
                       "frame, expected (0, 0, 1)"))
      << lines(iris);
  auto fg = aircraftProblems(q, xml, vehicle("fg_quad"), assets);
  EXPECT_TRUE(mentions(fg,
                       "Models/fg_quad.xml: animation[1]: property /engines/engine[4]/rpm: native-fdm writes "
                       "/engines/engine[0..3]/rpm only"))
      << lines(fg);
  EXPECT_TRUE(mentions(fg,
                       "Models/fg_quad.xml: rotor2: turns with /engines/engine[4]/rpm, expected "
                       "/engines/engine[1]/rpm"))
      << lines(fg);
  auto dipo = aircraftProblems(q, xml, vehicle("dipo_quad"), assets);
  EXPECT_EQ(lines(dipo), "Models/dipo_quad.xml: rotor1: factor 1, expected -1 (cw seen from above)\n");
  auto cf = aircraftProblems(q, xml, vehicle("crazyflie"), assets);
  EXPECT_TRUE(mentions(cf, "quadsim-crazyflie-set.xml: sim/view[0]/internal: expected true")) << lines(cf);
  EXPECT_TRUE(mentions(cf,
                       "quadsim-crazyflie-set.xml: consumables/fuel/tank[3]: needs capacity-gal_us >= 10 and "
                       "density-ppg > 0"))
      << lines(cf);
  EXPECT_TRUE(mentions(cf, "Models/crazyflie.xml: path: crazyflie.ac differs from assets/crazyflie.ac")) << lines(cf);
  // AND the unbroken ones stay clean
  EXPECT_EQ(lines(aircraftProblems(q, xml, vehicle("iris"), assets)).find("quadsim-iris-set.xml"), std::string::npos);
}

}  // namespace
}  // namespace quadsim
