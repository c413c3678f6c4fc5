// A fault parsed from one timeline entry, for the fault tests.
#pragma once

#include <string>

#include "engine/config/config_node.h"
#include "engine/physics/vehicle_config.h"
#include "faults/fault_spec.h"
#include "tests/test_support.h"
#include "tests/test_vehicles.h"

namespace quadsim::test {

/// Parses one timeline entry's fault map, as the scenario parser will: the fault sits at
/// line 2, key path timeline[0].fault.
inline FaultSpec faultFrom(const std::string& flow_map, const VehicleConfig& v = quadVehicle()) {
  const ConfigNode root =
      ConfigNode::parse("timeline:\n  - {at_s: 1, fault: " + flow_map + "}\n", "scenarios/x.yaml");
  return parseFault(root.require("timeline")[0].require("fault"), v);
}

}  // namespace quadsim::test
