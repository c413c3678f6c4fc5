#include "bench/hil_bench.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "app/runner.h"
#include "app/scenario/scenario.h"

extern char** environ;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One lockstep flight with quadsim-fc in `protocol`; prints one line.
void flyOnce(const std::string& src, const std::string& out, const std::string& protocol) {
  const std::string scenario = src + "/scenarios/takeoff_hover_land.yaml";
  const std::string link = "{type: external, link: {protocol: " + protocol + ", rate_hz: 1000, peer: \"127.0.0.1:9\"}}";
  const std::string port_file = out + "/fc-port-" + protocol;
  std::filesystem::create_directories(out);
  std::filesystem::remove(port_file);
  std::vector<std::string> args = {QUADSIM_FC_BINARY, "--scenario", scenario, "--set", "controller=" + link,
                                   "--bind", "127.0.0.1:0", "--port-file", port_file, "--quiet"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    std::printf("HIL lockstep %-6s: cannot start quadsim-fc\n", protocol.c_str());
    return;
  }
  std::string port;
  for (int i = 0; i < 1000 && port.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    port = slurp(port_file);
  }
  quadsim::ScenarioConfig sc = quadsim::loadScenario(
      scenario, {"controller=" + link, "controller.link.peer=127.0.0.1:" + port.substr(0, port.find('\n'))});
  const std::string dir = out + "/hil-" + protocol;
  const quadsim::RunReport r = quadsim::runScenario(sc, quadsim::RunOptions{.out_dir = dir});
  int status = 0;
  waitpid(pid, &status, 0);
  const nlohmann::json link_j = nlohmann::json::parse(slurp(dir + "/summary.json"))["link"];
  const double exchanges = link_j["exchanges"].get<double>();
  std::printf("HIL lockstep %-6s 1 kHz, takeoff_hover_land  %8.0f exchanges/s  %5.1fx real time  "
              "RTT p50 %5.1f us  p99 %6.1f us  (exit %d, %0.f timeouts)\n",
              protocol.c_str(), exchanges / r.wall_time_s, r.real_time_factor,
              link_j.value("rtt_p50_us", 0.0), link_j.value("rtt_p99_us", 0.0), r.exit_code,
              link_j["timeouts"].get<double>());
}

}  // namespace

void benchHilLockstep(const std::string& source_dir, const std::string& out_dir) {
  flyOnce(source_dir, out_dir, "raw");
  flyOnce(source_dir, out_dir, "framed");
}
