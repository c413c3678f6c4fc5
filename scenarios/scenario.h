// Scenario files (DESIGN.md §5): what to fly, in which world, with which commands.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/body_state.h"
#include "engine/config_node.h"
#include "engine/vehicle_config.h"
#include "engine/world.h"

namespace quadsim {

enum class ControllerType { kOpenLoop };

/// Geodetic origin of the world frame (used by sensors and interop outputs).
struct Home {
  double lat_deg = 37.6189;  // KSFO
  double lon_deg = -122.375;
  double alt_m = 4;
};

/// A timeline entry, resolved to the physics tick at which it fires.
struct TimelineEntry {
  double at_s = 0;
  int64_t tick = 0;
  std::string where;           // "file:line" for messages and events
  std::vector<double> motors;  // open-loop throttle per channel
};

struct ScenarioConfig {
  std::string file;
  std::string name;
  std::string description;
  std::string vehicle_file;
  VehicleConfig vehicle;
  double duration_s = 0;
  uint64_t seed = 0;
  WorldConfig world;
  Home home;
  double log_rate_hz = 100;
  ControllerType controller = ControllerType::kOpenLoop;
  BodyState initial;
  std::vector<double> initial_omega_radps;  // one per rotor
  std::vector<TimelineEntry> timeline;      // sorted by tick, file order kept for ties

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
