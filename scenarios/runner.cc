#include "scenarios/runner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.h"
#include "engine/euler.h"
#include "engine/flight_log.h"
#include "engine/output_file.h"
#include "engine/world.h"
#include "scenarios/progress.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

std::string joinNumbers(const std::vector<double>& v) {
  std::ostringstream out;
  for (size_t i = 0; i < v.size(); ++i) out << (i ? " " : "") << v[i];
  return out.str();
}

// A state the physics can no longer represent: NaN, or beyond any sane flight envelope.
bool diverged(const BodyState& s) {
  return !s.p_WB.allFinite() || !s.v_WB_W.allFinite() || !s.w_WB_B.allFinite() ||
         !s.q_WB.coeffs().allFinite() || s.p_WB.norm() > 1e6 || s.v_WB_W.norm() > 1e4;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

RunReport runScenario(const ScenarioConfig& sc, const RunOptions& options) {
  fs::create_directories(options.out_dir);
  const fs::path dir(options.out_dir);

  World world(sc.world);
  const size_t id = world.addVehicle(buildVehicle(sc.vehicle, world.dt_s()));
  Vehicle& vehicle = world.vehicle(id);
  vehicle.setState(sc.initial);
  vehicle.setRotorSpeeds(sc.initial_omega_radps);
  std::vector<double> commands(vehicle.rotorCount(), 0.0);
  vehicle.setMotorCommands(commands);

  FlightLog log((dir / "log.csv").string(), vehicle);
  EventLog events((dir / "events.csv").string());
  RunReport report;
  double max_altitude_m = sc.initial.p_WB.z();

  const int64_t total = sc.totalTicks();
  const int64_t per_row = sc.ticksPerLogRow();
  const double dt = world.dt_s();
  size_t next_entry = 0;
  ProgressLine progress(sc.name, options.progress);
  events.append(0, "start",
                "vehicle " + sc.vehicle.name + ", seed " + std::to_string(sc.seed));

  const auto wall_start = std::chrono::steady_clock::now();
  for (int64_t k = 0;; ++k) {
    const double t_s = static_cast<double>(k) * dt;
    // Timeline: entries due at this tick, in file order.
    while (next_entry < sc.timeline.size() && sc.timeline[next_entry].tick <= k) {
      const TimelineEntry& e = sc.timeline[next_entry++];
      commands = e.motors;
      vehicle.setMotorCommands(commands);
      events.append(t_s, "motors", joinNumbers(e.motors));
    }
    if (k % per_row == 0) {
      const BodyState s = vehicle.state();
      if (diverged(s)) {
        report.exit_code = 3;
        report.error = "state diverged at t = " + std::to_string(t_s) + " s";
        events.append(t_s, "diverged", report.error);
        break;
      }
      max_altitude_m = std::max(max_altitude_m, s.p_WB.z());
      log.append(t_s, vehicle);
    }
    if (k == total) break;
    world.step();
    progress.update(static_cast<double>(k) * dt, sc.duration_s, "s");
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  progress.finish();

  report.ticks = world.tick();
  report.sim_time_s = world.time_s();
  report.wall_time_s = wall_s;
  report.real_time_factor = wall_s > 0 ? report.sim_time_s / wall_s : 0.0;
  report.log_rows = log.rows();
  events.append(world.time_s(), "end", report.exit_code == 0 ? "ok" : report.error);

  const BodyState final_state = vehicle.state();
  const Eigen::Vector3d rpy = eulerFromQuat(final_state.q_WB);
  nlohmann::json motors = nlohmann::json::array();
  for (size_t i = 0; i < vehicle.rotorCount(); ++i)
    motors.push_back(vehicle.rotor(i).state().omega_radps);
  nlohmann::json summary = {
      {"scenario", sc.name},
      {"scenario_file", sc.file},
      {"vehicle", sc.vehicle.name},
      {"vehicle_file", sc.vehicle_file},
      {"seed", sc.seed},
      {"status", report.exit_code == 0 ? "ok" : "failed"},
      {"exit_code", report.exit_code},
      {"physics_rate_hz", sc.world.rate_hz},
      {"log_rate_hz", sc.log_rate_hz},
      {"ticks", report.ticks},
      {"sim_time_s", report.sim_time_s},
      {"wall_time_s", report.wall_time_s},
      {"real_time_factor", report.real_time_factor},
      {"log_rows", report.log_rows},
      {"events", events.count()},
      {"max_altitude_m", max_altitude_m},
      {"final_state",
       {{"position_m", vec(final_state.p_WB)},
        {"velocity_mps", vec(final_state.v_WB_W)},
        {"attitude_deg", {radToDeg(rpy[0]), radToDeg(rpy[1]), radToDeg(rpy[2])}},
        {"rates_radps", vec(final_state.w_WB_B)},
        {"motors_radps", motors}}},
      {"expectations", nlohmann::json::array()},
  };
  if (report.exit_code != 0) summary["error"] = report.error;

  OutputFile summary_file((dir / "summary.json").string());
  summary_file.write(summary.dump(2) + "\n");
  // summary.json goes last: its presence says the other files are complete.
  log.commit();
  events.commit();
  summary_file.commit();
  return report;
}

}  // namespace quadsim
