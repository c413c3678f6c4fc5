// A four-rotor vehicle for the fault tests: the default sensors and an iris-like motor.
#pragma once

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "engine/config/config_node.h"
#include "engine/core/errors.h"
#include "engine/physics/vehicle_config.h"
#include "faults/fault_spec.h"

namespace quadsim::test {

inline VehicleConfig quadVehicle() {
  VehicleConfig v;
  v.name = "test_quad";
  v.mass_kg = 1.5;
  MotorConfig m;
  m.kf_Ns2 = 5.84e-6;
  m.km_Nms2 = 3.504e-7;
  m.tau_up_s = 0.0125;
  m.tau_down_s = 0.025;
  m.omega_max_radps = 1100;
  m.cr_radps = 1100;
  for (int i = 0; i < 4; ++i) {
    RotorConfig r;
    r.motor = m;
    v.rotors.push_back(r);
  }
  return v;
}

/// Parses one timeline entry's fault map, as the scenario parser will: the fault sits at
/// line 2, key path timeline[0].fault.
inline FaultSpec faultFrom(const std::string& flow_map, const VehicleConfig& v = quadVehicle()) {
  const ConfigNode root =
      ConfigNode::parse("timeline:\n  - {at_s: 1, fault: " + flow_map + "}\n", "scenarios/x.yaml");
  return parseFault(root.require("timeline")[0].require("fault"), v);
}

/// The text of the InputError `f` throws, "(no error)" if none.
inline std::string inputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return "(wrong exception)";
  }
  return "(no error)";
}

}  // namespace quadsim::test
