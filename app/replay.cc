#include "app/replay.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "engine/config/config_node.h"
#include "engine/config/input_file.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "realtime/flightgear_output.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

// log.csv as text cells, with its header's column indices.
struct LogTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int find(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
  size_t need(const std::string& name) const {
    const int i = find(name);
    if (i < 0) throw InputError(path, 1, name, "log.csv has no such column");
    return static_cast<size_t>(i);
  }
  double number(size_t row, size_t col) const {
    const std::string& cell = rows[row].at(col);
    try {
      size_t used = 0;
      const double v = std::stod(cell, &used);
      if (used == cell.size()) return v;
    } catch (const std::exception&) {
    }
    // Row r of the table is line r + 2 of the file (the header is line 1, no blank lines).
    throw InputError(path, static_cast<int>(row + 2), header.at(col), "not a number: \"" + cell + "\"");
  }
};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) cells.push_back(cell);
  return cells;
}

LogTable readLog(const std::string& path) {
  checkInputFile(path, kMaxLogFileBytes, "log");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot read the log");
  LogTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, 1, "", "empty log");
  t.header = splitCsv(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    t.rows.push_back(splitCsv(line));
    if (t.rows.back().size() != t.header.size())
      throw InputError(path, static_cast<int>(t.rows.size() + 1), "", "row has a different number of cells than the header");
  }
  if (t.rows.size() < 2) throw InputError(path, 0, "", "a replay needs at least two rows");
  return t;
}

nlohmann::json summaryBeside(const std::string& log_path) {
  const fs::path p = fs::path(log_path).parent_path() / "summary.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) return nullptr;
  const std::string text = readInputFile(p.string(), kMaxYamlFileBytes, "summary.json");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(p.string(), 0, "", "not valid JSON");
  }
}

// A value of summary.json of the expected type; else an InputError naming the file and key.
template <typename T>
T summaryValue(const nlohmann::json& summary, const std::string& log_path, const std::string& key,
               const char* expected) {
  const fs::path p = fs::path(log_path).parent_path() / "summary.json";
  try {
    const nlohmann::json* v = &summary;
    for (size_t start = 0, dot = 0; dot != std::string::npos; start = dot + 1) {
      dot = key.find('.', start);
      v = &v->at(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    }
    return v->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(p.string(), 0, key, std::string("expected ") + expected + " (is this a quadsim summary.json?)");
  }
}

}  // namespace

ReplayReport replayLog(const ReplayOptions& o) {
  const LogTable log = readLog(o.log_path);
  GeodeticPoint home;
  if (o.home) {
    home = *o.home;
  } else {
    const nlohmann::json s = summaryBeside(o.log_path);
    if (s.is_null() || !s.contains("home"))
      throw InputError(o.log_path, 0, "home",
                       "no summary.json with a home beside the log: give --home LAT,LON,ALT");
    home = GeodeticPoint{summaryValue<double>(s, o.log_path, "home.lat_deg", "a number"),
                         summaryValue<double>(s, o.log_path, "home.lon_deg", "a number"),
                         summaryValue<double>(s, o.log_path, "home.alt_m", "a number")};
  }
  const size_t t = log.need("t_s");
  const size_t px = log.need("pos_x_m"), vx = log.need("vel_x_mps"), roll = log.need("roll_deg");
  const size_t p = log.need("p_radps");
  std::vector<size_t> omega;
  for (int i = 0; log.find("omega" + std::to_string(i) + "_radps") >= 0; ++i)
    omega.push_back(log.need("omega" + std::to_string(i) + "_radps"));
  const int wind = log.find("wind_x_mps");

  // Rows are evenly spaced in time (the log rate): the pacer's tick is one row.
  const double row_dt = log.number(1, t) - log.number(0, t);
  if (!(row_dt > 0)) throw InputError(o.log_path, 3, "t_s", "time does not increase");
  FlightGearOutputConfig fc;
  fc.peer = o.flightgear;
  fc.where = "--flightgear";
  fc.rate_hz = std::min(o.rate_hz, 1.0 / row_dt);  // packet j: the first row at or after j / rate
  FlightGearOutput out(fc, home, 1.0 / row_dt);
  double z_rest = 1e300;
  for (size_t i = 0; i < log.rows.size(); ++i) z_rest = std::min(z_rest, log.number(i, px + 2));

  Pacer pacer(row_dt, o.speed);
  pacer.start();
  FgVehicleState s;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < log.rows.size(); ++i) {
    const double t_s = log.number(i, t);
    const Eigen::Vector3d v(log.number(i, vx), log.number(i, vx + 1), log.number(i, vx + 2));
    const auto tick = static_cast<int64_t>(i);
    if (out.due(tick)) {
      s.t_s = t_s;
      s.p_WB = {log.number(i, px), log.number(i, px + 1), log.number(i, px + 2)};
      s.v_WB_W = v;
      s.a_WB_W = i > 0 ? Eigen::Vector3d((v - v_prev) / row_dt) : Eigen::Vector3d::Zero();
      s.q_WB = quatFromEuler(degToRad(log.number(i, roll)), degToRad(log.number(i, roll + 1)),
                             degToRad(log.number(i, roll + 2)));
      s.w_WB_B = {log.number(i, p), log.number(i, p + 1), log.number(i, p + 2)};
      s.omega_radps.clear();
      for (size_t c : omega) s.omega_radps.push_back(log.number(i, c));
      if (wind >= 0) {
        const auto w = static_cast<size_t>(wind);
        s.wind_W = {log.number(i, w), log.number(i, w + 1), log.number(i, w + 2)};
      }
      s.agl_m = s.p_WB.z();
      s.on_ground = s.p_WB.z() < z_rest + 0.005;  // the log has no contact column: lowest height seen
      out.observe(tick, s);
    }
    v_prev = v;
    if (i + 1 < log.rows.size()) pacer.endTick(tick);
  }
  ReplayReport r;
  r.packets = out.sent();
  r.send_failures = out.failed();
  r.duration_s = log.number(log.rows.size() - 1, t) - log.number(0, t);
  r.pacing = pacer.stats();
  return r;
}

std::string sticksScenarioFromLog(const std::string& log_path, const std::string& scenario_arg) {
  const LogTable log = readLog(log_path);
  const nlohmann::json summary = summaryBeside(log_path);
  std::string scenario_path = scenario_arg;
  if (scenario_path.empty()) {
    if (summary.is_null() || !summary.contains("scenario_file"))
      throw InputError(log_path, 0, "scenario", "no summary.json beside the log: give --scenario FILE");
    scenario_path = summaryValue<std::string>(summary, log_path, "scenario_file", "a file name");
  }
  const size_t t = log.need("t_s");
  const size_t thr = log.need("stick_throttle_deg"), rol = log.need("stick_roll_deg");
  const size_t pit = log.need("stick_pitch_deg"), yaw = log.need("stick_yaw_deg");

  // Read as every scenario is (a regular file, size limit, syntax errors with their line).
  YAML::Node root = ConfigNode::loadFile(scenario_path).yaml();
  if (!root.IsMap()) throw InputError(scenario_path, 1, "", "expected a scenario (a map)");
  // The vehicle by absolute path, so the new file may live anywhere.
  if (summary.is_object() && summary.contains("vehicle_file"))
    root["vehicle"] =
        fs::absolute(summaryValue<std::string>(summary, log_path, "vehicle_file", "a file name")).string();
  if (summary.is_object() && summary.contains("seed") && scenario_arg.empty())
    root["seed"] = summaryValue<uint64_t>(summary, log_path, "seed", "a non-negative integer");
  if (root["name"] && root["name"].IsScalar()) root["name"] = root["name"].Scalar() + "_sticks_replay";
  YAML::Node timeline(YAML::NodeType::Sequence);
  if (root["timeline"] && root["timeline"].IsSequence())
    for (const YAML::Node& e : root["timeline"])
      if (!e["sticks"]) timeline.push_back(e);
  // One entry per change, the values as log.csv wrote them (quantised, so exact).
  const std::vector<std::string>* last = nullptr;
  for (const auto& row : log.rows) {
    const bool same = last != nullptr && (*last)[thr] == row[thr] && (*last)[rol] == row[rol] &&
                      (*last)[pit] == row[pit] && (*last)[yaw] == row[yaw];
    const bool unset = row[thr] == "nan";
    if (!same && !unset) {
      YAML::Node e(YAML::NodeType::Map);
      e.SetStyle(YAML::EmitterStyle::Flow);
      e["at_s"] = row[t];
      YAML::Node sticks(YAML::NodeType::Map);
      sticks["throttle_deg"] = row[thr];
      sticks["roll_deg"] = row[rol];
      sticks["pitch_deg"] = row[pit];
      sticks["yaw_deg"] = row[yaw];
      e["sticks"] = sticks;
      timeline.push_back(e);
    }
    last = &row;
  }
  root["timeline"] = timeline;
  YAML::Emitter emit;
  emit << root;
  std::string text = "# Re-flies the stick input recorded in ";
  text.append(log_path).append(" (quadsim replay-sticks).\n").append(emit.c_str()).append("\n");
  return text;
}

}  // namespace quadsim
