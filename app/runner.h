// Runs one scenario and writes its outputs (DESIGN.md §2 tick order, §5 outputs).
#pragma once

#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/tick_hooks.h"

namespace quadsim {

/// Wall time spent in each phase of the tick (DESIGN.md §2), for make bench.
struct PhaseTimes {
  double physics_s = 0;     // motors, forces, Bullet step, contacts
  double wind_s = 0;
  double sensors_s = 0;
  double estimator_s = 0;
  double controller_s = 0;  // timeline, commander, controller, mixer
  double logging_s = 0;     // log.csv rows and metric samples
};

struct RunOptions {
  std::string out_dir;    // created if missing
  bool progress = false;  // a single updating line on stderr
  PhaseTimes* phases = nullptr;  // when set, the runner times each phase (costs ~0.2 us/tick)
  RealtimeOptions realtime = {};  // pacing, FlightGear stream, joystick (scenarios/tick_hooks.h)
};

struct RunReport {
  int exit_code = 0;  // 0 ok, 1 an expectation failed, 3 runtime failure (diverged state)
  std::string error;  // why, when exit_code == 3
  std::vector<std::string> failed_expectations;  // messages, when exit_code == 1
  bool crashed = false;
  int64_t ticks = 0;
  double sim_time_s = 0;
  double wall_time_s = 0;
  double real_time_factor = 0;
  size_t log_rows = 0;
  std::optional<PacingStats> pacing;  // with --realtime
};

/// Flies the scenario and writes log.csv, events.csv and summary.json into
/// options.out_dir, each complete or not at all (a temporary name, renamed at the end).
/// Throws RuntimeFailure when an output cannot be written.
RunReport runScenario(const ScenarioConfig& scenario, const RunOptions& options);

}  // namespace quadsim
