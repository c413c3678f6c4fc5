// Scenario files (DESIGN.md §5): what to fly, in which world, with which commands.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/body_state.h"
#include "engine/config_node.h"
#include "engine/vehicle_config.h"
#include "engine/wind.h"
#include "faults/fault_spec.h"
#include "render/snapshot.h"
#include "engine/world.h"
#include "realtime/realtime_config.h"
#include "hil/link_config.h"

namespace quadsim {

enum class ControllerType { kOpenLoop, kCascaded, kPd, kExternal };
enum class EstimatorType { kNone, kComplementary, kTruth };

/// Geodetic origin of the world frame (used by sensors and interop outputs).
struct Home {
  double lat_deg = 37.6189;  // KSFO
  double lon_deg = -122.375;
  double alt_m = 4;
};

/// A `when:` trigger: fires at the first tick on which every given condition holds
/// (read on the true state after the previous physics step).
struct WhenTrigger {
  std::optional<double> altitude_above_m;
  std::optional<double> altitude_below_m;
  std::optional<double> speed_above_mps;
  std::string after_event;  // an event kind that must have happened (crash, takeoff, ...)
};

/// What a timeline entry does.
struct Command {
  enum class Kind { kMotors, kArm, kDisarm, kTakeoff, kHold, kGoto, kLand, kSticks, kFault, kClearFault, kSnapshot };
  Kind kind = Kind::kMotors;
  double altitude_m = 0;                                // takeoff
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // goto
  std::optional<double> yaw_deg;                         // goto (default: keep)
  double speed_mps = 0;                                  // goto, land (0 = default)
  double throttle_deg = 0, roll_deg = 0, pitch_deg = 0, yaw_stick_deg = 0;  // sticks
  std::optional<FaultSpec> fault;  // kFault
  std::string clear;               // kClearFault: a fault id, or "all"
  std::optional<SnapshotSpec> snapshot;  // kSnapshot: an image of this tick (DESIGN.md §7)
};

/// A timeline entry: `at_s` resolved to the physics tick at which it fires, or a `when`.
struct TimelineEntry {
  double at_s = 0;
  int64_t tick = std::numeric_limits<int64_t>::max();  // max for `when` entries
  std::optional<WhenTrigger> when;
  std::string where;           // "file:line" for messages and events
  std::string key;             // "timeline[3]"
  Command command;
  std::vector<double> motors;  // kMotors: open-loop throttle per channel
};

/// One `expect:` entry: a metric over an optional window compared with a bound.
struct Expectation {
  enum class Op { kBelow, kAbove, kEquals, kWithin };
  std::string metric;
  std::optional<std::pair<double, double>> window_s;
  Op op = Op::kBelow;
  double value = 0;   // below, above, equals (booleans as 0/1)
  double lo = 0, hi = 0;  // within
  std::string where;  // "file:line"
  std::string text;   // the comparison as written, for messages ("below 0.3")
};

/// The metrics a scenario can expect on (scenarios/metrics.h computes them).
const std::vector<std::string>& knownMetrics();

struct ScenarioConfig {
  std::string file;
  std::string name;
  std::string description;
  std::string vehicle_file;
  VehicleConfig vehicle;
  double duration_s = 0;
  uint64_t seed = 0;
  WorldConfig world;
  WindConfig wind;
  SensorsConfig sensors;  // the vehicle's, with the scenario's `sensors:` on top
  // Whether the sensors are simulated: always with a flight controller; in open loop only
  // when asked (a `sensors:` block or an estimator), since nothing else reads them.
  bool simulate_sensors = true;
  Home home;
  double log_rate_hz = 100;
  ControllerType controller = ControllerType::kOpenLoop;
  // Default: complementary for the built-in controllers, none for open loop (nothing
  // consumes an estimate; its log columns then read nan).
  EstimatorType estimator = EstimatorType::kComplementary;
  bool end_on_crash = true;  // a crash ends the run (the outputs say so)
  BodyState initial;
  std::vector<double> initial_omega_radps;  // one per rotor
  std::vector<TimelineEntry> timeline;      // sorted by tick, file order kept for ties
  std::vector<Expectation> expectations;
  OutputsConfig outputs;  // `outputs:` streams (FlightGear)
  PilotConfig pilot;      // `pilot:` joystick axis mapping, for `quadsim run --joystick`
  LinkConfig link;  // controller type external: the HIL link (hil/link_config.h)

  int64_t totalTicks() const;
  int64_t ticksPerLogRow() const;
};

/// Reads and validates a scenario; `overrides` are `--set key=value` assignments applied
/// before validation. Throws InputError naming file, line and key.
ScenarioConfig loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
ScenarioConfig parseScenario(const ConfigNode& root);

/// True when a parsed YAML file looks like a vehicle file rather than a scenario.
bool looksLikeVehicle(const ConfigNode& root);

}  // namespace quadsim
