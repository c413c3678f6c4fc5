// Reads and validates vehicle files (DESIGN.md §5). Every problem is an InputError naming
// the file, the line and the key.
#pragma once

#include <string>
#include <vector>

#include "engine/config/config_node.h"
#include "engine/physics/vehicle_config.h"
#include "engine/sensors/sensors.h"
#include "vehicles/sensor_overrides.h"

namespace quadsim {

/// A vehicle file: the airframe the physics and the controllers use, and the sensor figures
/// of the vehicle (shared/reference/sensors.md defaults with the file's `sensors:` on top).
struct VehicleFile {
  VehicleConfig vehicle;
  SensorsConfig sensors;
  SensorOrigins sensor_origins;  // where the file set sensor rates (checked by a scenario)
};

/// Parses and validates a vehicle file.
VehicleFile readVehicleFile(const std::string& path);
/// Parses and validates an already-read vehicle document.
VehicleFile parseVehicleFile(const ConfigNode& root);
/// The airframe of a vehicle file (its sensors dropped).
VehicleConfig loadVehicleFile(const std::string& path);
VehicleConfig parseVehicle(const ConfigNode& root);

/// The document's `description:`, the one sentence `quadsim list vehicles` shows (what the
/// vehicle is and where its numbers come from); "" when there is none (optional in a user's
/// file, present in every shipped one). parseVehicle validates it too; it is read apart
/// because VehicleConfig (engine/) is what flies and the description only informs.
std::string vehicleDescription(const ConfigNode& root);

/// Finds a vehicle named in a scenario: a name from `<data>/vehicles/` (`iris`), or a path
/// (contains '/' or ends in .yaml) relative to `base_dir`. Throws InputError at `where`
/// naming the known vehicles when there is no such file.
std::string resolveVehicleFile(const std::string& name_or_path, const std::string& base_dir,
                               const ConfigNode& where);

/// Names of the vehicles shipped in `<data>/vehicles/`, sorted.
std::vector<std::string> listVehicles();

/// The folder holding vehicles/, scenarios/ and assets/: $QUADSIM_DATA_DIR, else the
/// installed data <folder of the running program>/../share/quadsim (when it holds vehicles/),
/// else the source tree the binaries were built from.
std::string dataDir();

}  // namespace quadsim
