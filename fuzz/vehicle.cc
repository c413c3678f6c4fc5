// Fuzz target: vehicle files, through readVehicleFile (what a scenario's `vehicle:` and
// `quadsim check` of a vehicle file read), from a file in the scratch folder.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "vehicles/vehicle_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadsim;
  if (size > fuzz::maxFileInputBytes()) return 0;
  const std::string path = fuzz::writeScratchFile("vehicle.yaml", data, size);
  fuzz::expectOnlyInputErrors("vehicle", fuzz::Location::kFileAndLine, [&] { readVehicleFile(path); });
  return 0;
}
