// Turns a VehicleConfig into a Bullet rigid body and rotor set.
#pragma once

#include <memory>

#include "engine/physics/vehicle.h"
#include "engine/physics/vehicle_config.h"

namespace quadsim {

/// Builds the vehicle: mass and inertia from the config (not from the collision shape), the
/// inertia diagonalised into Bullet's principal frame, the collision shape placed in it,
/// Bullet's implicit gyroscopic term on, damping off. Starts at the origin, at rest.
std::unique_ptr<Vehicle> buildVehicle(const VehicleConfig& config, double dt_s);

}  // namespace quadsim
