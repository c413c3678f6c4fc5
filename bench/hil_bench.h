// make bench, HIL section: lockstep exchanges with quadsim-fc over loopback.
#pragma once

#include <string>

/// Flies takeoff_hover_land with quadsim-fc over UDP lockstep at a 1 kHz exchange (raw and
/// framed) and prints exchanges per second, the real-time factor and the round trip p50/p99.
void benchHilLockstep(const std::string& source_dir, const std::string& out_dir);
