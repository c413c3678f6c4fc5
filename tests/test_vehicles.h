// Vehicles the test suites share (library quadsim_test_support).
#pragma once

#include <string>

#include "engine/physics/vehicle_config.h"

namespace quadsim::test {

/// The shipped airframe vehicles/<name>.yaml of the source tree.
VehicleConfig shippedVehicle(const std::string& name);

/// A four-rotor vehicle with the default sensors and an iris-like motor (kf 5.84e-6,
/// km 3.504e-7, tau 12.5/25 ms, omega_max = cr = 1100 rad/s), every rotor at the origin.
VehicleConfig quadVehicle();

/// A hexarotor built here, not shipped: 6 iris motors on a 0.25 m circle, arms at 30 + 60 k
/// deg, spins alternating ccw/cw from channel 0; 2.5 kg (thrust-to-weight 1.73), inertia of
/// a 550-class hex.
VehicleConfig hexarotor();

}  // namespace quadsim::test
