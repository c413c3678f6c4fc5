// Replaying a recorded flight (log.csv): to FlightGear in real time (`quadsim replay`), and
// its stick columns back into a scenario that re-flies it (`quadsim replay-sticks`).
#pragma once

#include <optional>
#include <string>

#include "engine/core/geodetic.h"
#include "realtime/pacer.h"

namespace quadsim {

struct ReplayOptions {
  std::string log_path;
  std::string flightgear;  // host:port
  double speed = 1;
  double rate_hz = 30;                // packets per simulated second
  std::optional<GeodeticPoint> home;  // default: "home" in the summary.json beside the log
};

struct ReplayReport {
  int64_t packets = 0;
  int64_t send_failures = 0;
  double duration_s = 0;  // simulated time replayed
  PacingStats pacing;
};

/// Streams the log's rows to FlightGear, paced to t_s / speed; throws InputError when the
/// log lacks a column or no home is known.
ReplayReport replayLog(const ReplayOptions& options);

/// A scenario (YAML text) that re-flies the stick input recorded in `log_path`: the given
/// scenario (default: summary.json's scenario_file and seed) with its own `sticks` entries
/// replaced by one `{at_s, sticks}` entry per change in the log's stick columns.
std::string sticksScenarioFromLog(const std::string& log_path, const std::string& scenario_path);

}  // namespace quadsim
