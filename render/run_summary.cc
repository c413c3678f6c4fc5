#include "render/run_summary.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"
#include "engine/core/euler.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

// The value at `key` of `parent`, which must exist and be of type `want`, else InputError.
const json& need(const json& parent, const std::string& key, json::value_t want, const char* what,
                 const std::string& file, const std::string& where) {
  const std::string at = where.empty() ? key : where + "." + key;
  if (!parent.is_object() || !parent.contains(key)) throw InputError(file, 0, at, "missing");
  const json& v = parent.at(key);
  const bool number_ok = want == json::value_t::number_float && v.is_number();
  if (v.type() != want && !number_ok) throw InputError(file, 0, at, std::string("expected ") + what + ", got " + v.dump());
  return v;
}

Eigen::Vector3d vector3(const json& parent, const std::string& key, const std::string& file, const std::string& where) {
  const json& a = need(parent, key, json::value_t::array, "[x, y, z]", file, where);
  if (a.size() != 3 || !std::all_of(a.begin(), a.end(), [](const json& e) { return e.is_number(); }))
    throw InputError(file, 0, where + "." + key, "expected [x, y, z], got " + a.dump());
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

std::vector<BoxObstacle> obstacles(const json& summary, const std::string& file) {
  std::vector<BoxObstacle> out;
  if (!summary.contains("world")) return out;  // a run from before the key existed
  const json& world = need(summary, "world", json::value_t::object, "an object", file, "");
  if (!world.contains("obstacles")) return out;
  const json& list = need(world, "obstacles", json::value_t::array, "a list", file, "world");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "world.obstacles[" + std::to_string(i) + "]";
    BoxObstacle box;
    box.size_m = vector3(list[i], "box_m", file, where);
    if (!(box.size_m.array() > 0).all()) throw InputError(file, 0, where + ".box_m", "edge lengths must be positive");
    box.p_WO = vector3(list[i], "position_m", file, where);
    box.yaw_rad = degToRad(need(list[i], "yaw_deg", json::value_t::number_float, "degrees", file, where).get<double>());
    out.push_back(box);
  }
  return out;
}

}  // namespace

std::optional<RunSummary> readRunSummary(const std::string& log_path) {
  const fs::path p = fs::path(log_path).parent_path() / "summary.json";
  std::ifstream in(p);
  if (!in) return std::nullopt;
  RunSummary s;
  s.path = p.string();
  json summary;
  try {
    summary = json::parse(in);
  } catch (const json::exception&) {
    throw InputError(s.path, 0, "", "not valid JSON");
  }
  if (!summary.is_object()) throw InputError(s.path, 0, "", "expected a JSON object");
  s.vehicle = need(summary, "vehicle", json::value_t::string, "a name", s.path, "").get<std::string>();
  s.vehicle_file = need(summary, "vehicle_file", json::value_t::string, "a path", s.path, "").get<std::string>();
  s.scene.obstacles = obstacles(summary, s.path);
  if (summary.contains("crash") && !summary.at("crash").is_null()) {
    const json& crash = need(summary, "crash", json::value_t::object, "an object or null", s.path, "");
    s.crash = CrashMark{need(crash, "t_s", json::value_t::number_float, "seconds", s.path, "crash").get<double>(),
                        need(crash, "reason", json::value_t::string, "a text", s.path, "crash").get<std::string>()};
  }
  return s;
}

}  // namespace quadsim
