#include "bench/autopilot_bench.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/runner.h"
#include "app/scenario/scenario.h"

namespace {

nlohmann::json summaryOf(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  std::stringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

// One flight of `scenario` with its firmware on instance 9; prints two lines.
void flyFirmware(const std::string& what, const char* env, const std::string& scenario, const std::string& out) {
  const char* dir = std::getenv(env);
  if (dir == nullptr || *dir == '\0') {
    std::printf("%-8s skipped: %s is not set (the folder of its SITL build)\n", what.c_str(), env);
    return;
  }
  try {
    const quadsim::ScenarioConfig sc = quadsim::loadScenario(scenario, {"controller.instance=9"});
    const quadsim::RunReport r = quadsim::runScenario(sc, quadsim::RunOptions{.out_dir = out});
    const nlohmann::json s = summaryOf(out);
    const nlohmann::json& link = s["link"];
    const double exchanges = link["exchanges"].get<double>();
    std::printf("%-8s takeoff_hover_land: %.0f s sim in %.2f s wall = %.1fx real time, exit %d; %.0f lockstep exchanges "
                "(%.0f/s), %llu timeouts\n",
                what.c_str(), r.sim_time_s, r.wall_time_s, r.real_time_factor, r.exit_code, exchanges,
                exchanges / r.wall_time_s, static_cast<unsigned long long>(link["timeouts"].get<uint64_t>()));
    if (link.contains("rtt_p50_us"))
      std::printf("         round trip p50 %.0f us  p99 %.0f us", link["rtt_p50_us"].get<double>(),
                  link["rtt_p99_us"].get<double>());
    if (link.contains("own_us_per_exchange"))
      std::printf("  quadsim's own share %.1f us per exchange (answer to next HIL_SENSOR; waiting for PX4 %.2f s)",
                  link["own_us_per_exchange"].get<double>(), link["wait_wall_s"].get<double>());
    std::printf("\n");
  } catch (const std::exception& e) {
    std::printf("%-8s failed: %s\n", what.c_str(), e.what());
  }
}

}  // namespace

void benchAutopilots(const std::string& src, const std::string& out) {
  std::printf("\nreal autopilots in lockstep (scenarios/px4, scenarios/ardupilot; instance 9)\n");
  flyFirmware("PX4", "QUADSIM_PX4_DIR", src + "/scenarios/px4/takeoff_hover_land.yaml", out + "/px4");
  flyFirmware("ArduPilot", "QUADSIM_ARDUPILOT_DIR", src + "/scenarios/ardupilot/takeoff_hover_land.yaml",
              out + "/ardupilot");
}
