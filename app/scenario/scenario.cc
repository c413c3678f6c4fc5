#include "app/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/config/config_node.h"
#include "engine/control/mixer.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/core/format.h"
#include "engine/sim/metrics.h"
#include "hil/quadsim_hil.h"
#include "vehicles/sensor_overrides.h"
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

void readWind(const ConfigNode& w, WindConfig* c) {
  w.expectMap({"mean_mps", "turbulence", "gusts"});
  c->mean_mps = w.getVector3("mean_mps", Eigen::Vector3d::Zero());
  if (w.has("turbulence")) {
    const ConfigNode t = w.get("turbulence");
    TurbulenceConfig& tc = c->turbulence;
    if (!t.isMap()) {
      const std::string kind = t.asString();
      if (kind == "none") {
        tc.kind = TurbulenceKind::kNone;
      } else if (kind == "light") {
        tc.kind = TurbulenceKind::kLight;
      } else if (kind == "moderate") {
        tc.kind = TurbulenceKind::kModerate;
      } else if (kind == "severe") {
        tc.kind = TurbulenceKind::kSevere;
      } else {
        t.fail("expected none, light, moderate, severe or {sigma_mps: [u, v, w]}, got \"" + kind + "\"");
      }
    } else {
      t.expectMap({"sigma_mps", "length_m"});
      tc.kind = TurbulenceKind::kExplicit;
      const ConfigNode sig = t.require("sigma_mps");
      const Eigen::Vector3d sigma = sig.asVector3();
      if ((sigma.array() < 0).any()) sig.fail("must not be negative");
      tc.sigma_u_mps = sigma.x();
      tc.sigma_v_mps = sigma.y();
      tc.sigma_w_mps = sigma.z();
      if (t.has("length_m")) {
        const ConfigNode len = t.get("length_m");
        const Eigen::Vector3d L = len.asVector3();
        if (!(L.array() > 0).all()) len.fail("scale lengths must be positive");
        tc.length_u_m = L.x();
        tc.length_v_m = L.y();
        tc.length_w_m = L.z();
      }
    }
  }
  if (w.has("gusts")) {
    const ConfigNode gusts = w.get("gusts");
    for (size_t i = 0; i < gusts.size(); ++i) {
      const ConfigNode g = gusts[i];
      g.expectMap({"start_s", "duration_s", "ramp_s", "peak_mps"});
      GustConfig gc;
      gc.start_s = g.require("start_s").nonNegative();
      gc.duration_s = g.require("duration_s").positive();
      gc.ramp_s = g.has("ramp_s") ? g.get("ramp_s").nonNegative() : 0.0;
      gc.peak_mps = g.require("peak_mps").asVector3();
      c->gusts.push_back(gc);
    }
  }
  if (const auto problem = findWindConfigProblem(*c)) {
    // Name the offending key at the closest line we know.
    ConfigNode at = w;
    if (problem->key.rfind("gusts[", 0) == 0 && w.has("gusts")) {
      const size_t i = std::stoul(problem->key.substr(6));
      if (i < w.get("gusts").size()) at = w.get("gusts")[i];
    }
    throw InputError(w.file(), at.line(), w.keyPath() + "." + problem->key, problem->problem);
  }
}

void readWorld(const ConfigNode& w, ScenarioConfig* s) {
  w.expectMap({"gravity_mps2", "ground", "friction", "restitution", "obstacles", "home", "wind"});
  if (w.has("wind")) readWind(w.get("wind"), &s->wind);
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

// A vehicle that starts in the air with a flight controller is already flying (unless
// `initial: {flying: false}`): armed, holding its initial position, rotors at hover speed
// unless `motors_radps` says otherwise.
void readFlyingStart(const ConfigNode& in, ScenarioConfig* s) {
  constexpr double kAirborne_m = 0.05;  // lowest point this far above the ground: in the air
  const bool in_air = !s->world.ground || lowestPointZ(s->vehicle.collision, s->initial) > kAirborne_m;
  const bool controlled = s->controller != ControllerType::kOpenLoop;
  s->start_flying = in_air && controlled;
  if (!in.isNull() && in.has("flying")) {
    const ConfigNode f = in.get("flying");
    s->start_flying = f.asBool();
    if (s->start_flying && !controlled) f.fail("a vehicle flies at the start only with a flight controller, not open_loop");
    if (s->start_flying && !in_air)
      f.fail("the vehicle starts on the ground (its lowest point within " + formatNumber(kAirborne_m) +
             " m of z = 0): raise initial.position_m");
  }
  if (!s->start_flying || (!in.isNull() && in.has("motors_radps"))) return;
  try {
    s->initial_omega_radps = hoverSpeeds_radps(s->vehicle, s->world.gravity_mps2);
  } catch (const std::invalid_argument& e) {
    in.fail(std::string("cannot start in flight: ") + e.what());
  }
}

void readInitial(const ConfigNode& root, ScenarioConfig* s) {
  const size_t n_rotors = s->vehicle.rotors.size();
  s->initial = BodyState{};
  s->initial.p_WB = {0, 0, s->world.ground ? s->vehicle.collision.bottom_m() : 0.0};
  s->initial_omega_radps.assign(n_rotors, 0.0);
  if (!root.has("initial")) {
    readFlyingStart(root.get("initial"), s);
    return;
  }

  const ConfigNode in = root.get("initial");
  in.expectMap({"position_m", "velocity_mps", "attitude_deg", "rates_radps", "motors_radps", "flying"});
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
  readFlyingStart(in, s);
}

WhenTrigger readWhen(const ConfigNode& w) {
  w.expectMap({"altitude_above_m", "altitude_below_m", "speed_above_mps", "after_event"});
  WhenTrigger t;
  if (w.has("altitude_above_m")) t.altitude_above_m = w.get("altitude_above_m").asDouble();
  if (w.has("altitude_below_m")) t.altitude_below_m = w.get("altitude_below_m").asDouble();
  if (w.has("speed_above_mps")) t.speed_above_mps = w.get("speed_above_mps").nonNegative();
  if (w.has("after_event")) {
    t.after_event = w.get("after_event").asString();
    if (t.after_event.empty()) w.get("after_event").fail("must name an event kind");
  }
  if (w.keys().empty()) w.fail("needs at least one condition");
  return t;
}

// Throws unless `n` is an empty map (or null): `hold: {}`, `land: {}`.
void expectEmptyOr(const ConfigNode& n, std::initializer_list<std::string_view> allowed) {
  if (n.isNull()) return;
  n.expectMap(allowed);
}

// What one timeline entry does. A fault or a snapshot is read into *fault / *snapshot; the
// caller numbers them once the timeline is sorted.
void readAction(const ConfigNode& e, const std::string& action, const ScenarioConfig& s,
                TimelineEntry* entry, std::optional<FaultSpec>* fault, std::optional<SnapshotSpec>* snapshot) {
  using Kind = TimelineEntry::Kind;
  const ConfigNode a = e.get(action);
  const bool open_loop = s.controller == ControllerType::kOpenLoop;
  if (action == "fault") {
    entry->kind = Kind::kFault;
    *fault = parseFault(a, s.vehicle);
    return;
  }
  if (action == "clear_fault") {
    entry->kind = Kind::kClearFault;
    entry->clear = a.asString();
    if (entry->clear.empty()) a.fail("expected a fault id or all");
    return;
  }
  if (action == "snapshot") {
    entry->kind = Kind::kSnapshot;
    *snapshot = parseSnapshot(a);
    return;
  }
  if (action == "motors") {
    if (!open_loop) a.fail("motors commands need controller type open_loop");
    entry->kind = Kind::kMotors;
    entry->motors = a.asDoubles();
    const size_t n = s.vehicle.rotors.size();
    if (entry->motors.size() != n)
      a.fail("expected " + std::to_string(n) + " commands (one per rotor of " + s.vehicle.name +
             "), got " + std::to_string(entry->motors.size()));
    for (size_t k = 0; k < n; ++k) a[k].inRange(0, 1);
    return;
  }
  if (open_loop) a.fail("needs a flight controller (controller type cascaded or pd)");
  entry->kind = Kind::kCommand;
  Command& c = entry->command;
  if (action == "arm" || action == "disarm") {
    if (!a.asBool()) a.fail("expected true");
    c.kind = action == "arm" ? Command::Kind::kArm : Command::Kind::kDisarm;
  } else if (action == "takeoff") {
    a.expectMap({"altitude_m"});
    c.kind = Command::Kind::kTakeoff;
    c.altitude_m = a.require("altitude_m").positive();
  } else if (action == "hold") {
    expectEmptyOr(a, {});
    c.kind = Command::Kind::kHold;
  } else if (action == "goto") {
    a.expectMap({"position_m", "yaw_deg", "speed_mps"});
    c.kind = Command::Kind::kGoto;
    c.position_m = a.require("position_m").asVector3();
    if (a.has("yaw_deg")) c.yaw_rad = degToRad(a.get("yaw_deg").inRange(-360, 360));
    if (a.has("speed_mps")) c.speed_mps = a.get("speed_mps").positive();
  } else if (action == "land") {
    expectEmptyOr(a, {"speed_mps"});
    c.kind = Command::Kind::kLand;
    if (!a.isNull() && a.has("speed_mps")) c.speed_mps = a.get("speed_mps").positive();
  } else if (action == "sticks") {
    a.expectMap({"throttle_deg", "roll_deg", "pitch_deg", "yaw_deg"});
    c.kind = Command::Kind::kSticks;
    c.throttle_deg = a.require("throttle_deg").inRange(0, 65);
    c.roll_deg = a.has("roll_deg") ? a.get("roll_deg").inRange(-65, 65) : 0.0;
    c.pitch_deg = a.has("pitch_deg") ? a.get("pitch_deg").inRange(-65, 65) : 0.0;
    c.yaw_stick_deg = a.has("yaw_deg") ? a.get("yaw_deg").inRange(-65, 65) : 0.0;
  }
}

// Names are normal paths (parseSnapshot); one that is a folder of another fails too.
void checkSnapshotFile(const ConfigNode& e, const SnapshotSpec& mine_spec, const std::vector<TimelineEntry>& others,
                       const std::vector<std::optional<SnapshotSpec>>& other_specs) {
  const std::filesystem::path mine(mine_spec.file);
  for (size_t i = 0; i < others.size(); ++i) {
    if (!other_specs[i]) continue;
    const TimelineEntry& other = others[i];
    const std::filesystem::path theirs(other_specs[i]->file);
    if (mine == theirs)
      e.get("snapshot").get("file").fail("already written by " + other.key + " (" + other.where + ")");
    const auto [a, b] = std::mismatch(mine.begin(), mine.end(), theirs.begin(), theirs.end());
    if (a == mine.end() || b == theirs.end())
      e.get("snapshot").get("file").fail("\"" + mine.string() + "\" and \"" + theirs.string() + "\" of " +
                                         other.key + " (" + other.where + "): one would be a folder of the other");
  }
}

void readTimeline(const ConfigNode& root, ScenarioConfig* s) {
  if (!root.has("timeline")) return;
  static const std::vector<std::string> kActions = {"motors", "arm",  "disarm", "takeoff",
                                                    "hold",   "goto", "land",   "sticks",
                                                    "fault",  "clear_fault", "snapshot"};
  std::vector<std::string> allowed = {"at_s", "when"};
  allowed.insert(allowed.end(), kActions.begin(), kActions.end());
  const ConfigNode tl = root.get("timeline");
  std::vector<TimelineEntry> entries;
  std::vector<std::optional<FaultSpec>> faults;
  std::vector<std::optional<SnapshotSpec>> snapshots;
  for (size_t i = 0; i < tl.size(); ++i) {
    const ConfigNode e = tl[i];
    e.expectMap(allowed);
    TimelineEntry entry;
    entry.where = e.file() + ":" + std::to_string(e.line());
    entry.key = e.keyPath();
    if (e.has("at_s") == e.has("when")) e.fail("needs exactly one trigger: at_s or when");
    if (e.has("at_s")) {
      // Entries after the end are valid and never fire (so --set duration_s can shorten
      // any scenario, and a run with an entry past the end equals one without it).
      entry.at_s = e.get("at_s").nonNegative();
      // The first tick at or after at_s (within a microtick, so 0.3 s fires at tick 300).
      entry.tick = static_cast<int64_t>(std::ceil(entry.at_s * s->world.rate_hz - 1e-6));
    } else {
      entry.when = readWhen(e.get("when"));
    }
    std::string action;
    for (const std::string& a : kActions) {
      if (!e.has(a)) continue;
      if (!action.empty()) e.fail("has two actions (" + action + " and " + a + "): use two entries");
      action = a;
    }
    if (action.empty()) {
      std::string list;
      for (const auto& a : kActions) list.append(list.empty() ? "" : ", ").append(a);
      e.fail("needs an action (" + list + ")");
    }
    std::optional<FaultSpec> fault;
    std::optional<SnapshotSpec> snapshot;
    readAction(e, action, *s, &entry, &fault, &snapshot);
    if (snapshot) checkSnapshotFile(e, *snapshot, entries, snapshots);
    entries.push_back(std::move(entry));
    faults.push_back(std::move(fault));
    snapshots.push_back(std::move(snapshot));
  }
  // Sorted by tick, file order kept for ties; faults and snapshots numbered in that order.
  std::vector<size_t> order(entries.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return entries[a].tick < entries[b].tick; });
  for (const size_t i : order) {
    TimelineEntry& entry = entries[i];
    if (faults[i]) {
      entry.index = s->faults.size();
      s->faults.push_back(std::move(*faults[i]));
    } else if (snapshots[i]) {
      entry.index = s->snapshots.size();
      s->snapshots.push_back(std::move(*snapshots[i]));
    }
    s->timeline.push_back(std::move(entry));
  }
}

void readExpectations(const ConfigNode& root, ScenarioConfig* s) {
  if (!root.has("expect")) return;
  const ConfigNode list = root.get("expect");
  for (size_t i = 0; i < list.size(); ++i) {
    const ConfigNode e = list[i];
    e.expectMap({"metric", "window_s", "below", "above", "equals", "within"});
    Expectation x;
    x.where = e.file() + ":" + std::to_string(e.line());
    const ConfigNode metric = e.require("metric");
    x.metric = metric.asString();
    const auto& known = knownMetrics();
    if (!isKnownMetric(x.metric, s->vehicle.rotors.size())) {
      std::string names;
      for (const auto& k : known) names.append(names.empty() ? "" : ", ").append(k);
      metric.fail("unknown metric \"" + x.metric + "\" (known: " + names + ")");
    }
    if (e.has("window_s")) {
      const ConfigNode w = e.get("window_s");
      const std::vector<double> v = w.asDoubles();
      if (v.size() != 2 || v[0] < 0 || v[1] <= v[0])
        w.fail("expected [t0, t1] with 0 <= t0 < t1");
      x.window_s = std::make_pair(v[0], v[1]);
    }
    int ops = 0;
    for (const char* op : {"below", "above", "equals", "within"}) ops += e.has(op) ? 1 : 0;
    if (ops != 1) e.fail("needs exactly one comparison: below, above, equals or within");
    std::ostringstream text;
    if (e.has("below")) {
      x.op = Expectation::Op::kBelow;
      x.value = e.get("below").asDouble();
      text << "below " << x.value;
    } else if (e.has("above")) {
      x.op = Expectation::Op::kAbove;
      x.value = e.get("above").asDouble();
      text << "above " << x.value;
    } else if (e.has("equals")) {
      x.op = Expectation::Op::kEquals;
      const ConfigNode v = e.get("equals");
      const std::string raw = v.asString();
      if (raw == "true" || raw == "false") {
        x.value = raw == "true" ? 1 : 0;
        text << "equals " << raw;
      } else {
        x.value = v.asDouble();
        text << "equals " << x.value;
      }
    } else {
      x.op = Expectation::Op::kWithin;
      const ConfigNode w = e.get("within");
      const std::vector<double> v = w.asDoubles();
      if (v.size() != 2 || v[1] < v[0]) w.fail("expected [lo, hi] with lo <= hi");
      x.lo = v[0];
      x.hi = v[1];
      text << "within [" << x.lo << ", " << x.hi << "]";
    }
    x.text = text.str();
    s->expectations.push_back(x);
  }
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
                  "log", "initial", "controller", "sensors", "timeline", "expect",
                  "end_on_crash", "outputs", "pilot"});
  ScenarioConfig s;
  s.file = root.file();
  s.name = root.getString("name", fs::path(root.file()).stem().string());
  s.description = root.getString("description", "");

  const ConfigNode vehicle = root.require("vehicle");
  s.vehicle_file =
      resolveVehicleFile(vehicle.asString(), fs::path(root.file()).parent_path().string(), vehicle);
  VehicleFile vehicle_file = readVehicleFile(s.vehicle_file);
  s.vehicle = std::move(vehicle_file.vehicle);
  s.sensors = std::move(vehicle_file.sensors);
  if (root.has("sensors")) readSensorOverrides(root.get("sensors"), &s.sensors);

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
  s.controller = ControllerType::kCascaded;  // the default (DESIGN.md §4)
  if (root.has("controller")) {
    const ConfigNode c = root.get("controller");
    c.expectMap({"type", "estimator", "link"});
    const ConfigNode type = c.get("type");
    const std::string t = type.isNull() ? "cascaded" : type.asString();
    if (t == "open_loop") {
      s.controller = ControllerType::kOpenLoop;
    } else if (t == "cascaded") {
      s.controller = ControllerType::kCascaded;
    } else if (t == "pd") {
      s.controller = ControllerType::kPd;
    } else if (t == "external") {
      s.controller = ControllerType::kExternal;
    } else {
      type.fail("unknown controller \"" + t + "\" (available: cascaded, pd, open_loop, external)");
    }
    if (c.has("link") && s.controller != ControllerType::kExternal)
      c.get("link").fail("only controller type external has a link");
    if (s.controller == ControllerType::kExternal) {
      s.link = parseLinkConfig(c.get("link"));
      const ConfigNode link = c.get("link");
      const ConfigNode rate = link.has("rate_hz") ? link.get("rate_hz") : c;
      divisorOf(rate, s.link.rate_hz, s.world.rate_hz);
      // A framed state carries at most QSHL_MAX_IMU samples: every IMU sample between two
      // exchanges must fit, or samples would be lost.
      const double imu_hz = std::min(s.sensors.imu.rate_hz, s.world.rate_hz);
      const double per_state = std::ceil(imu_hz / s.link.rate_hz - 1e-9);
      if (s.link.protocol == LinkProtocol::kFramed && per_state > QSHL_MAX_IMU) {
        std::ostringstream msg;
        msg << "rate " << s.link.rate_hz << " Hz puts up to " << per_state << " IMU samples (sensors.imu.rate_hz "
            << imu_hz << " Hz) in a framed state, which carries at most " << QSHL_MAX_IMU << ": use at least "
            << imu_hz / QSHL_MAX_IMU << " Hz";
        rate.fail(msg.str());
      }
    }
    if (c.has("estimator")) {
      const ConfigNode est = c.get("estimator");
      const std::string e = est.asString();
      if (e == "complementary") {
        s.estimator = EstimatorType::kComplementary;
      } else if (e == "truth") {
        s.estimator = EstimatorType::kTruth;
      } else {
        est.fail("unknown estimator \"" + e + "\" (available: complementary, truth)");
      }
    }
  }
  const bool estimator_given = root.has("controller") && root.get("controller").has("estimator");
  if (s.controller == ControllerType::kOpenLoop && !estimator_given) s.estimator = EstimatorType::kNone;
  s.simulate_sensors = s.controller != ControllerType::kOpenLoop || root.has("sensors") ||
                       s.estimator == EstimatorType::kComplementary;
  s.end_on_crash = root.getBool("end_on_crash", true);
  readInitial(root, &s);
  readTimeline(root, &s);
  readExpectations(root, &s);
  if (root.has("outputs")) s.outputs = readOutputs(root.get("outputs"), s.world.rate_hz);
  if (root.has("pilot")) s.pilot = readPilot(root.get("pilot"));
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
