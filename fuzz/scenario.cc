// Fuzz target: scenario files, through loadScenario (the reader `quadsim check` and `run`
// use), from a file in the scratch folder. Vehicles are found by name in the data folder.
#include <cstddef>
#include <cstdint>

#include "app/scenario/scenario.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadsim;
  if (size > fuzz::maxFileInputBytes()) return 0;
  const std::string path = fuzz::writeScratchFile("scenario.yaml", data, size);
  fuzz::expectOnlyInputErrors("scenario", fuzz::Location::kFileAndLine, [&] { loadScenario(path); });
  return 0;
}
