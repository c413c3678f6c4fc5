#include "scenarios/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/config_node.h"
#include "engine/errors.h"
#include "engine/euler.h"
#include "vehicles/vehicle_file.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

// Rate in Hz that must divide the physics rate exactly.
int64_t divisorOf(const ConfigNode& n, double rate_hz, double physics_hz) {
  const double ratio = physics_hz / rate_hz;
  const auto k = static_cast<int64_t>(std::llround(ratio));
  if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio) {
    std::ostringstream msg;
    msg << "rate " << rate_hz << " Hz must divide the physics rate " << physics_hz << " Hz";
    n.fail(msg.str());
  }
  return k;
}

void readWorld(const ConfigNode& w, ScenarioConfig* s) {
  w.expectMap({"gravity_mps2", "ground", "friction", "restitution", "obstacles", "home"});
  WorldConfig& wc = s->world;
  if (w.has("gravity_mps2")) wc.gravity_mps2 = w.get("gravity_mps2").nonNegative();
  wc.ground = w.getBool("ground", true);
  if (w.has("friction")) wc.friction = w.get("friction").inRange(0, 10);
  if (w.has("restitution")) wc.restitution = w.get("restitution").inRange(0, 1);
  if (w.has("obstacles")) {
    const ConfigNode obs = w.get("obstacles");
    for (size_t i = 0; i < obs.size(); ++i) {
      const ConfigNode o = obs[i];
      o.expectMap({"box_m", "position_m", "yaw_deg"});
      BoxObstacle b;
      const ConfigNode size = o.require("box_m");
      b.size_m = size.asVector3();
      if (!(b.size_m.array() > 0).all()) size.fail("edge lengths must be positive");
      b.p_WO = o.require("position_m").asVector3();
      b.yaw_rad = degToRad(o.getDouble("yaw_deg", 0));
      wc.obstacles.push_back(b);
    }
  }
  if (w.has("home")) {
    const ConfigNode h = w.get("home");
    h.expectMap({"lat_deg", "lon_deg", "alt_m"});
    if (h.has("lat_deg")) s->home.lat_deg = h.get("lat_deg").inRange(-90, 90);
    if (h.has("lon_deg")) s->home.lon_deg = h.get("lon_deg").inRange(-180, 180);
    if (h.has("alt_m")) s->home.alt_m = h.get("alt_m").asDouble();
  }
}

// Lowest z of the collision shape's bounding box for a pose (cylinders use their box).
double lowestPointZ(const CollisionConfig& c, const BodyState& s) {
  const Eigen::Vector3d half = c.kind == CollisionConfig::Kind::kBox
                                   ? Eigen::Vector3d(c.box_m / 2)
                                   : Eigen::Vector3d(c.radius_m, c.radius_m, c.length_m / 2);
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  double lowest = s.p_WB.z();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                 (i & 4 ? 1 : -1) * half.z());
    lowest = std::min(lowest, s.p_WB.z() + (R * corner).z());
  }
  return lowest;
}

void readInitial(const ConfigNode& root, ScenarioConfig* s) {
  const size_t n_rotors = s->vehicle.rotors.size();
  s->initial = BodyState{};
  s->initial.p_WB = {0, 0, s->world.ground ? s->vehicle.collision.bottom_m() : 0.0};
  s->initial_omega_radps.assign(n_rotors, 0.0);
  if (!root.has("initial")) return;

  const ConfigNode in = root.get("initial");
  in.expectMap({"position_m", "velocity_mps", "attitude_deg", "rates_radps", "motors_radps"});
  if (in.has("position_m")) s->initial.p_WB = in.get("position_m").asVector3();
  s->initial.v_WB_W = in.getVector3("velocity_mps", Eigen::Vector3d::Zero());
  const Eigen::Vector3d att = in.getVector3("attitude_deg", Eigen::Vector3d::Zero());
  s->initial.q_WB = quatFromEuler(degToRad(att.x()), degToRad(att.y()), degToRad(att.z()));
  s->initial.w_WB_B = in.getVector3("rates_radps", Eigen::Vector3d::Zero());
  if (in.has("motors_radps")) {
    const ConfigNode m = in.get("motors_radps");
    std::vector<double> w = m.asDoubles();
    if (w.size() != n_rotors)
      m.fail("expected " + std::to_string(n_rotors) + " values (one per rotor), got " +
             std::to_string(w.size()));
    for (size_t i = 0; i < w.size(); ++i) {
      const double max = s->vehicle.rotors[i].motor.omega_max_radps;
      if (w[i] < 0 || w[i] > max) m[i].inRange(0, max);
    }
    s->initial_omega_radps = w;
  }
  if (s->world.ground) {
    const double low = lowestPointZ(s->vehicle.collision, s->initial);
    if (low < -1e-9) {
      const ConfigNode where = in.has("position_m") ? in.get("position_m") : in;
      where.fail("puts the vehicle " + std::to_string(-low) +
                 " m into the ground (its collision shape must stay above z = 0)");
    }
  }
}

void readTimeline(const ConfigNode& root, ScenarioConfig* s) {
  if (!root.has("timeline")) return;
  const ConfigNode tl = root.get("timeline");
  const size_t n_rotors = s->vehicle.rotors.size();
  for (size_t i = 0; i < tl.size(); ++i) {
    const ConfigNode e = tl[i];
    e.expectMap({"at_s", "motors"});
    TimelineEntry entry;
    entry.where = e.file() + ":" + std::to_string(e.line());
    const ConfigNode at = e.require("at_s");
    // Entries after the end are valid and never fire (so --set duration_s can shorten any
    // scenario, and a run with an entry past the end equals one without it).
    entry.at_s = at.nonNegative();
    // The first tick at or after at_s (within a nanosecond, so that 0.3 s fires at tick 300).
    entry.tick = static_cast<int64_t>(std::ceil(entry.at_s * s->world.rate_hz - 1e-6));
    if (!e.has("motors")) e.fail("needs an action (motors)");
    const ConfigNode m = e.get("motors");
    entry.motors = m.asDoubles();
    if (entry.motors.size() != n_rotors)
      m.fail("expected " + std::to_string(n_rotors) + " commands (one per rotor of " +
             s->vehicle.name + "), got " + std::to_string(entry.motors.size()));
    for (size_t k = 0; k < n_rotors; ++k) m[k].inRange(0, 1);
    s->timeline.push_back(entry);
  }
  std::stable_sort(s->timeline.begin(), s->timeline.end(),
                   [](const TimelineEntry& a, const TimelineEntry& b) { return a.tick < b.tick; });
}

}  // namespace

int64_t ScenarioConfig::totalTicks() const {
  return static_cast<int64_t>(std::llround(duration_s * world.rate_hz));
}

int64_t ScenarioConfig::ticksPerLogRow() const {
  return static_cast<int64_t>(std::llround(world.rate_hz / log_rate_hz));
}

bool looksLikeVehicle(const ConfigNode& root) { return root.isMap() && root.has("rotors"); }

ScenarioConfig parseScenario(const ConfigNode& root) {
  root.expectMap({"name", "description", "vehicle", "duration_s", "seed", "world", "physics",
                  "log", "initial", "controller", "timeline"});
  ScenarioConfig s;
  s.file = root.file();
  s.name = root.getString("name", fs::path(root.file()).stem().string());
  s.description = root.getString("description", "");

  const ConfigNode vehicle = root.require("vehicle");
  s.vehicle_file =
      resolveVehicleFile(vehicle.asString(), fs::path(root.file()).parent_path().string(), vehicle);
  s.vehicle = loadVehicleFile(s.vehicle_file);

  const ConfigNode duration = root.require("duration_s");
  s.duration_s = duration.positive();
  if (root.has("seed")) {
    const ConfigNode seed = root.get("seed");
    const long long v = seed.asInt();
    if (v < 0) seed.fail("must not be negative");
    s.seed = static_cast<uint64_t>(v);
  }
  if (root.has("world")) readWorld(root.get("world"), &s);
  if (root.has("physics")) {
    const ConfigNode p = root.get("physics");
    p.expectMap({"rate_hz"});
    if (p.has("rate_hz")) s.world.rate_hz = p.get("rate_hz").inRange(10, 100000);
  }
  if (s.duration_s * s.world.rate_hz > 1e10) duration.fail("too long: more than 1e10 ticks");
  if (root.has("log")) {
    const ConfigNode l = root.get("log");
    l.expectMap({"rate_hz"});
    if (l.has("rate_hz")) {
      s.log_rate_hz = l.get("rate_hz").positive();
      divisorOf(l.get("rate_hz"), s.log_rate_hz, s.world.rate_hz);
    }
  }
  const double per_row = s.world.rate_hz / s.log_rate_hz;
  if (per_row < 1 || std::abs(per_row - std::round(per_row)) > 1e-9 * per_row) {
    s.log_rate_hz = s.world.rate_hz;  // the default 100 Hz does not fit: log every tick
  }
  if (root.has("controller")) {
    const ConfigNode c = root.get("controller");
    c.expectMap({"type"});
    const ConfigNode type = c.require("type");
    if (type.asString() != "open_loop")
      type.fail("unknown controller \"" + type.asString() + "\" (available: open_loop)");
  }
  readInitial(root, &s);
  readTimeline(root, &s);
  return s;
}

ScenarioConfig loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigNode root = ConfigNode::loadFile(path);
  for (const std::string& o : overrides) applyOverride(root.yaml(), o);
  if (looksLikeVehicle(root))
    throw InputError(path, 1, "", "this is a vehicle file, not a scenario");
  return parseScenario(root);
}

}  // namespace quadsim
