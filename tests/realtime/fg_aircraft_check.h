// Reads the FlightGear aircraft folder (flightgear/quadsim/, written by
// tools/make_fg_aircraft.py) and lists what FlightGear 2020.3 would load wrongly: for the
// FlightGear aircraft tests. XML goes through tests/realtime/xml_to_json.py (Python's
// xml.etree on expat, the parser FlightGear's XML reader uses); AC3D files are read here.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/physics/vehicle_config.h"

namespace quadsim::test {

/// One AC3D object: its name and the box of its vertices (file axes, metres, `loc` added).
struct AcObject {
  std::string name;
  Eigen::AlignedBox3d box;
};

/// The objects of an AC3D file in file order. Throws std::runtime_error naming the file.
std::vector<AcObject> readAcObjects(const std::filesystem::path& ac);

/// Every XML file under an aircraft folder, parsed in one python3 run, by path relative to
/// the folder ("Models/iris.xml"): {"tree": {"tag", "attrib", "text", "children"}} or
/// {"error": "file: line L, column C: message"}. Throws std::runtime_error when python3
/// cannot run.
nlohmann::json readXmlFolder(const std::filesystem::path& folder);

/// The text at a slash-separated path of child tags ("sim/model/path"), "" when absent. A
/// step may carry a PropertyList index: "tank[2]" is the tank with n="2" (or the third
/// tank without n).
std::string xmlText(const nlohmann::json& e, const std::string& path);

/// SimGear's reading of an AC3D file: (x, y, z) -> (x, -z, y), its y-up to z-up turn
/// (simgear/scene/model/ModelRegistry.cxx, ACProcessPolicy, applied to row vectors).
Eigen::Matrix3d acToModelRotation();

/// A model's <offsets> rotation: pitch about y, then roll about x, then heading about z,
/// each right-handed about the fixed axes (SGReaderWriterXML.cxx makes it with
/// osg::Matrix::makeRotate(pitch, Y, roll, X, heading, Z); osg::Quat's product applies its
/// left factor first).
Eigen::Matrix3d offsetsRotation(double pitch_deg, double roll_deg, double heading_deg);

/// Every problem of the aircraft quadsim-<vehicle.name> in `folder` (its XML read by
/// readXmlFolder), as "file: key: problem"; empty when FlightGear would show the vehicle as
/// quadsim flies it. `assets` holds the vehicle's AC3D model, which the folder must copy
/// byte for byte.
std::vector<std::string> aircraftProblems(const std::filesystem::path& folder, const nlohmann::json& xml,
                                          const VehicleConfig& vehicle, const std::filesystem::path& assets);

}  // namespace quadsim::test
