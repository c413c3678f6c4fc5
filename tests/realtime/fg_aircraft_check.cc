#include "tests/realtime/fg_aircraft_check.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "realtime/fg_net_fdm.h"
#include "realtime/flightgear_state.h"
#include "tests/test_support.h"

namespace quadsim::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

// "(x, y, z)", rounding-error sized parts (from the 90 degree turns) shown as 0.
std::string vec(const Eigen::Vector3d& v) {
  const Eigen::Vector3d c = v.unaryExpr([](double x) { return std::abs(x) < 1e-9 ? 0.0 : x; });
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%.6g, %.6g, %.6g)", c.x(), c.y(), c.z());
  return buf;
}

// Children of `e` with this tag, in file order.
std::vector<const json*> childrenNamed(const json& e, const std::string& tag) {
  std::vector<const json*> out;
  for (const json& c : e.at("children"))
    if (c.at("tag") == tag) out.push_back(&c);
  return out;
}

// The child "tag" or "tag[n]": by its n attribute when the children have one, else by order.
const json* step(const json& e, const std::string& s) {
  std::string tag = s;
  size_t index = 0;
  if (const size_t open = s.find('['); open != std::string::npos) {
    tag = s.substr(0, open);
    index = std::stoul(s.substr(open + 1));
  }
  const std::vector<const json*> all = childrenNamed(e, tag);
  for (const json* c : all)
    if (c->at("attrib").contains("n")) {
      if (c->at("attrib").at("n") == std::to_string(index)) return c;
    }
  size_t unnumbered = 0;
  for (const json* c : all)
    if (!c->at("attrib").contains("n") && unnumbered++ == index) return c;
  return nullptr;
}

double number(const json& e, const std::string& path, double absent) {
  const std::string t = xmlText(e, path);
  return t.empty() ? absent : std::stod(t);
}

Eigen::Vector3d vector3(const json& e, const std::string& path, const char* x, const char* y, const char* z) {
  return {number(e, path + "/" + x, 0), number(e, path + "/" + y, 0), number(e, path + "/" + z, 0)};
}

Eigen::Matrix3d rotation(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * kPi / 180, axis).toRotationMatrix();
}

// The checks of the -set.xml; returns the model file it names ("" when it names none).
fs::path checkSetFile(const fs::path& folder, const json& set, const std::string& file, std::vector<std::string>* out) {
  auto problem = [&](const std::string& key, const std::string& what) {
    out->push_back(file + ": " + key + ": " + what);
  };
  if (set.at("tag") != "PropertyList")
    problem("root", "expected PropertyList, got " + set.at("tag").get<std::string>());
  if (xmlText(set, "sim/flight-model") != "null")
    problem("sim/flight-model", "expected null (quadsim flies it), got \"" + xmlText(set, "sim/flight-model") + "\"");
  if (xmlText(set, "sim/view[0]/internal") != "true")
    problem("sim/view[0]/internal", "expected true: FlightGear hides the aircraft in view 0 otherwise");
  // Four tanks that read back what quadsim sends (a level needs a density, and survives a
  // script's level-norm only with a capacity).
  for (int t = 0; t < kFgMaxTanks; ++t) {
    const std::string tank = "consumables/fuel/tank[" + std::to_string(t) + "]";
    if (!(number(set, tank + "/capacity-gal_us", 0) >= kFgTankLevelGalUs) ||
        !(number(set, tank + "/density-ppg", 0) > 0))
      problem(tank, "needs capacity-gal_us >= " + std::to_string(static_cast<int>(kFgTankLevelGalUs)) +
                        " and density-ppg > 0, or FlightGear reads the fuel quadsim sends as 0");
  }
  // FlightGear resolves Aircraft/<name of the aircraft folder>/... inside that folder.
  const std::string model_path = xmlText(set, "sim/model/path");
  const std::string prefix = "Aircraft/" + folder.filename().string() + "/";
  if (model_path.rfind(prefix, 0) != 0) {
    problem("sim/model/path", "\"" + model_path + "\" does not start with " + prefix);
    return {};
  }
  const fs::path model = folder / model_path.substr(prefix.size());
  if (!fs::exists(model)) {
    problem("sim/model/path", model_path + ": no such file");
    return {};
  }
  return model;
}

// <offsets> must carry FLU into FlightGear's aft-right-up frame, with no shift: FlightGear
// puts the model origin where the packet's position is, and ours is the centre of mass.
void checkOffsets(const json& model, const std::string& file, std::vector<std::string>* out) {
  const Eigen::Matrix3d R = offsetsRotation(number(model, "offsets/pitch-deg", 0), number(model, "offsets/roll-deg", 0),
                                            number(model, "offsets/heading-deg", 0)) *
                            acToModelRotation();
  const struct {
    const char* name;
    Eigen::Vector3d flu, fg;
  } axes[] = {{"forward", Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()},
              {"left", Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()},
              {"up", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()}};
  for (const auto& a : axes)
    if ((R * a.flu - a.fg).norm() > 1e-9)
      out->push_back(file + ": offsets: body " + a.name + " ends up along " + vec(R * a.flu) +
                     " of FlightGear's aircraft frame, expected " + vec(a.fg));
  if (vector3(model, "offsets", "x-m", "y-m", "z-m").norm() != 0)
    out->push_back(file + ": offsets: x-m, y-m, z-m move the centre of mass off the packet's position");
}

using Boxes = std::map<std::string, Eigen::AlignedBox3d>;
using SpinsByObject = std::map<std::string, std::vector<const json*>>;

// Every animation names objects of the AC3D file and is a spin on an rpm native-fdm
// writes, or a scale of the whole vehicle. Returns the spins by the object they turn.
SpinsByObject checkAnimations(const json& model, const std::string& file, const Boxes& boxes,
                              const std::string& ac_name, std::vector<std::string>* out) {
  SpinsByObject spins;
  const std::vector<const json*> animations = childrenNamed(model, "animation");
  for (size_t i = 0; i < animations.size(); ++i) {
    const json& a = *animations[i];
    const std::string where = file + ": animation[" + std::to_string(i) + "]";
    std::vector<std::string> names;
    for (const json* o : childrenNamed(a, "object-name")) names.push_back(o->at("text"));
    for (const std::string& n : names)
      if (!boxes.count(n)) out->push_back(where + ": object-name " + n + ": no such object in " + ac_name);
    const std::string type = xmlText(a, "type");
    if (type == "spin") {
      static const std::regex kRpm(R"(/engines/engine\[([0-9]+)\]/rpm)");
      std::smatch m;
      const std::string property = xmlText(a, "property");
      if (!std::regex_match(property, m, kRpm) || std::stoi(m[1]) >= kFgMaxEngines)
        out->push_back(where + ": property " + property + ": native-fdm writes /engines/engine[0.." +
                       std::to_string(kFgMaxEngines - 1) + "]/rpm only");
      for (const std::string& n : names) spins[n].push_back(&a);
    } else if (type == "scale") {
      // A drawing scale for the whole vehicle: every object, the same on each axis.
      if (names.size() != boxes.size())
        out->push_back(where + ": a scale animation must list every object of " + ac_name);
      const Eigen::Vector3d s = vector3(a, "", "x-offset", "y-offset", "z-offset");
      if (s.x() != s.y() || s.y() != s.z())
        out->push_back(where + ": scale " + vec(s) + " is not the same on each axis");
    } else {
      out->push_back(where + ": type " + type + ": only spin and scale are expected");
    }
  }
  return spins;
}

// One spin animation per rotor, turned by the rpm native-fdm writes for it, the vehicle's
// way, about its hub and axis.
void checkRotors(const VehicleConfig& v, const std::string& file, const Boxes& boxes, const std::string& ac_name,
                 SpinsByObject spins, std::vector<std::string>* out) {
  const Eigen::Matrix3d L = acToModelRotation();
  for (size_t c = 0; c < v.rotors.size(); ++c) {
    const std::string rotor = "rotor" + std::to_string(c + 1);
    const std::string where = file + ": " + rotor;
    if (!boxes.count(rotor)) {
      out->push_back(where + ": no object " + rotor + " in " + ac_name);
      continue;
    }
    if (spins[rotor].size() != 1) {
      out->push_back(where + ": " + std::to_string(spins[rotor].size()) + " spin animations, expected 1");
      continue;
    }
    const json& a = *spins[rotor].front();
    // Past the packet's four engines, a rotor shows the first rotor with the same spin.
    size_t engine = c;
    if (c >= static_cast<size_t>(kFgMaxEngines)) {
      engine = 0;
      while (v.rotors[engine].spin != v.rotors[c].spin) ++engine;
    }
    const std::string want = "/engines/engine[" + std::to_string(engine) + "]/rpm";
    if (xmlText(a, "property") != want)
      out->push_back(where + ": turns with " + xmlText(a, "property") + ", expected " + want);
    const double factor = number(a, "factor", 1);
    if (factor != spinSign(v.rotors[c].spin))
      out->push_back(where + ": factor " + xmlText(a, "factor") + ", expected " +
                     (v.rotors[c].spin == Spin::kCcw ? "1 (ccw" : "-1 (cw") + " seen from above)");
    const Eigen::Vector3d centre = L * boxes.at(rotor).center();
    if ((vector3(a, "center", "x-m", "y-m", "z-m") - centre).norm() > 1e-6)
      out->push_back(where + ": center " + vec(vector3(a, "center", "x-m", "y-m", "z-m")) + ", expected " +
                     vec(centre) + " (the hub, in SimGear's axes of the AC3D file)");
    const Eigen::Vector3d axis = L * v.rotors[c].axis_B.normalized();
    const Eigen::Vector3d got = vector3(a, "axis", "x", "y", "z");
    if (got.norm() == 0 || (got.normalized() - axis).norm() > 1e-6)
      out->push_back(where + ": axis " + vec(got) + ", expected " + vec(axis) + " (body up, in SimGear's axes)");
  }
}

}  // namespace

std::vector<AcObject> readAcObjects(const fs::path& ac) {
  std::ifstream in(ac);
  if (!in) throw std::runtime_error(ac.string() + ": cannot read");
  std::vector<AcObject> out;
  AcObject* current = nullptr;
  Eigen::Vector3d loc = Eigen::Vector3d::Zero();
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "OBJECT") {
      out.push_back(AcObject{});
      current = &out.back();
      loc.setZero();
    } else if (key == "name" && current) {
      words >> std::quoted(current->name);
    } else if (key == "loc") {
      words >> loc.x() >> loc.y() >> loc.z();
    } else if (key == "numvert" && current) {
      int n = 0;
      words >> n;
      for (int k = 0; k < n && std::getline(in, line); ++k) {
        std::istringstream v(line);
        Eigen::Vector3d p;
        if (!(v >> p.x() >> p.y() >> p.z())) throw std::runtime_error(ac.string() + ": bad vertex \"" + line + "\"");
        current->box.extend(p + loc);
      }
    }
  }
  // The unnamed root ("OBJECT world") holds no geometry.
  std::erase_if(out, [](const AcObject& o) { return o.name.empty(); });
  return out;
}

json readXmlFolder(const fs::path& folder) {
  TempDir capture;
  std::string cmd = "python3 ";
  cmd.append(shellQuote(QUADSIM_SOURCE_DIR "/tests/realtime/xml_to_json.py"))
      .append(" ")
      .append(shellQuote(folder.string()));
  cmd.append(" >").append(shellQuote(capture.str("out"))).append(" 2>").append(shellQuote(capture.str("err")));
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(cmd + " failed: " + readFile(capture.path() / "err"));
  return json::parse(readFile(capture.path() / "out"));
}

std::string xmlText(const json& e, const std::string& path) {
  const json* at = &e;
  std::istringstream steps(path);
  std::string s;
  while (at && std::getline(steps, s, '/'))
    if (!s.empty()) at = step(*at, s);
  return at ? at->at("text").get<std::string>() : "";
}

Eigen::Matrix3d acToModelRotation() {
  Eigen::Matrix3d m;
  m << 1, 0, 0,  //
      0, 0, -1,  //
      0, 1, 0;
  return m;
}

Eigen::Matrix3d offsetsRotation(double pitch_deg, double roll_deg, double heading_deg) {
  return rotation(heading_deg, Eigen::Vector3d::UnitZ()) * rotation(roll_deg, Eigen::Vector3d::UnitX()) *
         rotation(pitch_deg, Eigen::Vector3d::UnitY());
}

std::vector<std::string> aircraftProblems(const fs::path& folder, const json& xml, const VehicleConfig& v,
                                          const fs::path& assets) {
  std::vector<std::string> out;
  if (v.model.scale != 1 || v.model.rotation_deg.norm() != 0)
    out.push_back(v.file + ": model: a scale or rotation is not carried into the FlightGear aircraft");
  // The parsed tree of a file of the folder, or nullptr with its problem noted.
  auto tree = [&](const std::string& file) -> const json* {
    if (!xml.contains(file)) {
      out.push_back(file + ": no such file");
      return nullptr;
    }
    if (xml.at(file).contains("error")) {
      out.push_back(xml.at(file).at("error"));
      return nullptr;
    }
    return &xml.at(file).at("tree");
  };
  const std::string set_file = "quadsim-" + v.name + "-set.xml";
  const json* set = tree(set_file);
  if (!set) return out;
  const fs::path model_file = checkSetFile(folder, *set, set_file, &out);
  if (model_file.empty()) return out;
  const std::string file = fs::relative(model_file, folder).string();
  const json* model_tree = tree(file);
  if (!model_tree) return out;
  const json& model = *model_tree;
  const std::string ac_name = xmlText(model, "path");
  const fs::path ac = model_file.parent_path() / ac_name;
  if (ac_name.empty() || !fs::exists(ac)) {
    out.push_back(file + ": path: " + ac_name + ": no such file");
    return out;
  }
  if (readFile(ac) != readFile(assets / v.model.file))
    out.push_back(file + ": path: " + ac_name + " differs from assets/" + v.model.file +
                  ": rerun tools/make_fg_aircraft.py");
  Boxes boxes;
  for (const AcObject& o : readAcObjects(ac)) boxes[o.name] = o.box;
  checkOffsets(model, file, &out);
  checkRotors(v, file, boxes, ac_name, checkAnimations(model, file, boxes, ac_name, &out), &out);
  return out;
}

}  // namespace quadsim::test
