// make bench, MAVLink section: the codec's cost per HIL_SENSOR frame (autopilot/mavlink/).
#pragma once

/// Encodes, parses and decodes HIL_SENSOR frames in memory and prints the cost per frame.
void benchMavlink();
