// make bench, autopilot section: the real PX4 and ArduPilot SITL flying their
// takeoff_hover_land scenarios in lockstep, when QUADSIM_PX4_DIR / QUADSIM_ARDUPILOT_DIR
// name their builds (skipped, said so, otherwise).
#pragma once

#include <string>

/// Prints, per firmware: sim time, wall time, real-time factor, lockstep exchanges per second,
/// round trip p50/p99, timeouts, and (PX4) quadsim's own share of each exchange.
void benchAutopilots(const std::string& source_dir, const std::string& out_dir);
