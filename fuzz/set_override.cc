// Fuzz target: `--set key.path=value` expressions (applyOverride, engine/config), applied to a
// shipped scenario by loadScenario as `quadsim run --set` does. Input: the first byte picks
// the scenario (its value modulo the list below), each further line is one assignment.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "fuzz/fuzz_support.h"

namespace {

// Scenarios with different blocks to override: timeline faults, waypoints, an external link,
// a pilot mapping, another vehicle.
const char* const kScenarios[] = {
    "scenarios/takeoff_hover_land.yaml", "scenarios/hover_motor_loss.yaml",
    "scenarios/waypoint_square.yaml",    "scenarios/rigs/dipo_pilot_sticks.yaml",
    "scenarios/rigs/dipo_xpc_pd.yaml",   "scenarios/faults/gps_glitch_10m.yaml",
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadsim;
  if (size == 0) return 0;
  const std::string scenario = std::string(QUADSIM_SOURCE_DIR) + "/" +
                               kScenarios[data[0] % (sizeof(kScenarios) / sizeof(kScenarios[0]))];
  std::vector<std::string> overrides;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  for (size_t at = 0; at < text.size();) {
    const size_t end = std::min(text.find('\n', at), text.size());
    overrides.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  fuzz::expectOnlyInputErrors("set_override", fuzz::Location::kFileAndLineOrKey,
                              [&] { loadScenario(scenario, overrides); });
  return 0;
}
