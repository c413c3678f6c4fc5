#include "app/runner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/progress.h"
#include "engine/control/cascaded_controller.h"
#include "engine/control/commander.h"
#include "engine/control/motor_failure_detector.h"
#include "engine/control/pd_controller.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/core/format.h"
#include "engine/core/output_file.h"
#include "engine/core/tick_period.h"
#include "engine/estimation/estimator.h"
#include "engine/physics/wind.h"
#include "engine/physics/world.h"
#include "engine/sensors/sensors.h"
#include "engine/sim/flight_log.h"
#include "engine/sim/metrics.h"
#include "faults/fault_set.h"
#include "hil/external_controller.h"
#include "render/render_plugin.h"
#include "vehicles/airframe_builder.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

constexpr double kMetricRate_hz = 100;  // metrics sample truth and set point at this rate

// A state the physics can no longer represent: NaN, or beyond any sane flight envelope.
bool diverged(const BodyState& s) {
  return !s.p_WB.allFinite() || !s.v_WB_W.allFinite() || !s.w_WB_B.allFinite() ||
         !s.q_WB.coeffs().allFinite() || s.p_WB.norm() > 1e6 || s.v_WB_W.norm() > 1e4;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

double tiltOf(const Eigen::Quaterniond& q_WB) {
  const double cos_tilt = (q_WB * Eigen::Vector3d::UnitZ()).z();
  return std::acos(std::clamp(cos_tilt, -1.0, 1.0));
}

// Ticks per period of a component running at rate_hz; it must divide the physics rate.
int64_t ticksPer(double rate_hz, const ScenarioConfig& sc, const std::string& what) {
  const double ratio = sc.world.rate_hz / rate_hz;
  const auto k = static_cast<int64_t>(std::llround(ratio));
  if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio)
    throw InputError(sc.file, 0, "physics.rate_hz",
                     "the " + what + " runs at " + formatNumber(rate_hz) + " Hz, which must divide the physics rate " +
                         formatNumber(sc.world.rate_hz) + " Hz");
  return k;
}

std::unique_ptr<Controller> makeController(const ScenarioConfig& sc) {
  switch (sc.controller) {
    case ControllerType::kOpenLoop:
      return nullptr;
    case ControllerType::kCascaded:
      return std::make_unique<CascadedController>(sc.vehicle, CascadedConfig{});
    case ControllerType::kPd:
      return std::make_unique<PdController>(sc.vehicle, PdConfig{});
    case ControllerType::kExternal:
      return std::make_unique<ExternalController>(sc.link, sc.vehicle, sc.world.rate_hz);
  }
  return nullptr;
}

// Extra log.csv columns after the required ones (DESIGN.md §5 order): sensor samples,
// estimate, set point, air velocity.
std::vector<LogColumn> logColumns() {
  return {{"gyro_x_radps"}, {"gyro_y_radps"}, {"gyro_z_radps"}, {"accel_x_mps2"}, {"accel_y_mps2"},
          {"accel_z_mps2"}, {"baro_alt_m", 4}, {"mag_x_gauss"}, {"mag_y_gauss"}, {"mag_z_gauss"},
          {"gps_lat_deg", 9}, {"gps_lon_deg", 9}, {"gps_alt_m", 4},
          {"est_pos_x_m"}, {"est_pos_y_m"}, {"est_pos_z_m"}, {"est_vel_x_mps"}, {"est_vel_y_mps"},
          {"est_vel_z_mps"}, {"est_roll_deg", 4}, {"est_pitch_deg", 4}, {"est_yaw_deg", 4},
          {"sp_pos_x_m"}, {"sp_pos_y_m"}, {"sp_pos_z_m"}, {"sp_yaw_deg", 4},
          {"wind_x_mps", 4}, {"wind_y_mps", 4}, {"wind_z_mps", 4}};
}

Estimate truthEstimate(const BodyState& s) {
  Estimate e;
  e.p_WB = s.p_WB;
  e.v_WB_W = s.v_WB_W;
  e.q_WB = s.q_WB;
  e.w_WB_B = s.w_WB_B;
  return e;
}

// Whether a `when` trigger holds on the true state and the events so far.
bool whenHolds(const WhenTrigger& w, const BodyState& s, const std::vector<std::string>& kinds) {
  if (w.altitude_above_m && !(s.p_WB.z() > *w.altitude_above_m)) return false;
  if (w.altitude_below_m && !(s.p_WB.z() < *w.altitude_below_m)) return false;
  if (w.speed_above_mps && !(s.v_WB_W.norm() > *w.speed_above_mps)) return false;
  if (!w.after_event.empty() &&
      std::find(kinds.begin(), kinds.end(), w.after_event) == kinds.end())
    return false;
  return true;
}

nlohmann::json firedFaults(const FaultSet& faults) {
  nlohmann::json out = nlohmann::json::array();
  for (const FiredFault& f : faults.fired()) {
    nlohmann::json j = {{"flag", f.flag}, {"detail", f.detail}, {"on_t_s", f.on_t_s}};
    if (!f.id.empty()) j["id"] = f.id;
    if (f.off_tick >= 0) {
      j["off_t_s"] = f.off_t_s;
      j["off_reason"] = f.off_reason;
    }
    out.push_back(j);
  }
  return out;
}

// Adds the time since the last lap to *slot when profiling (slot non-null).
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void lap(double* slot) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    *slot += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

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

  std::unique_ptr<Controller> controller = makeController(sc);
  const int64_t per_control = controller ? ticksPer(controller->rate_hz(), sc, "controller") : 1;
  const double control_dt = static_cast<double>(per_control) * world.dt_s();
  MotorFailureDetector motor_detector(sc.vehicle, MotorFailureDetectorConfig{});
  std::vector<double> rotor_speeds(vehicle.rotorCount(), 0.0);
  const int64_t per_metric =
      std::max<int64_t>(1, std::llround(sc.world.rate_hz / kMetricRate_hz));

  // Sensors and wind, each drawing from its own seeded stream.
  SensorContext sensor_context;
  sensor_context.physics_rate_hz = sc.world.rate_hz;
  sensor_context.scenario_seed = sc.seed;
  sensor_context.home = GeodeticPoint{sc.home.lat_deg, sc.home.lon_deg, sc.home.alt_m};
  sensor_context.gravity_mps2 = sc.world.gravity_mps2;
  sensor_context.config_file = sc.file;
  Sensors sensors(sc.sensors, sensor_context);
  // The wind is updated at 100 Hz (or the physics rate if lower) and held in between:
  // Dryden turbulence has its power far below 50 Hz (V / L ~ 0.02-0.5 1/s here), and its
  // filters are discretised exactly at that period.
  const int64_t per_wind = std::max<int64_t>(1, std::llround(sc.world.rate_hz / 100.0));
  Wind wind(sc.wind, sc.seed, static_cast<double>(per_wind) * world.dt_s());
  const bool has_wind = !sc.wind.mean_mps.isZero() || !sc.wind.gusts.empty() ||
                        sc.wind.turbulence.kind != TurbulenceKind::kNone;
  // The built-in controllers fly on the estimator's output unless `estimator: truth`.
  std::unique_ptr<Estimator> estimator;
  if (sc.estimator == EstimatorType::kComplementary) {
    EstimatorConfig ec;
    ec.initial_p_WB = sc.initial.p_WB;
    ec.attitude.drag_per_s = (sc.vehicle.drag_linear_Nspm.head<2>() / sc.vehicle.mass_kg).eval();
    ec.position.setGpsWeights(sc.sensors.gps);
    estimator = std::make_unique<Estimator>(ec, sensor_context, sc.sensors.mag.field);
  }

  // Faults: every timeline fault is declared up front (its log flag exists from tick 0).
  FaultSet faults(sc.vehicle, sc.seed, world.dt_s(),
                  GeodeticPoint{sc.home.lat_deg, sc.home.lon_deg, sc.home.alt_m});
  for (const FaultSpec& f : sc.faults) faults.declare(f);
  const bool any_faults = !faults.flagNames().empty();
  if (any_faults) vehicle.setMotorFaultHook(&faults);
  // An external controller (HIL) sees every sample and the truth; link faults apply to it.
  auto* external = dynamic_cast<ExternalController*>(controller.get());
  if (external && any_faults) external->attachFaults(&faults);
  std::vector<LogColumn> columns = logColumns();
  for (const std::string& flag : faults.flagNames()) columns.push_back({flag, 3});
  // Pacing, FlightGear stream, pilot. With sticks (scripted or live) the log records the
  // stick angles in force (nan before the first), so `quadsim replay-sticks` can re-fly them.
  TickHooks hooks(sc, options.realtime);
  const bool stick_columns =
      hooks.pilotActive() || std::any_of(sc.timeline.begin(), sc.timeline.end(), [](const TimelineEntry& e) {
        return e.kind == TimelineEntry::Kind::kCommand && e.command.kind == Command::Kind::kSticks;
      });
  std::optional<StickAngles> sticks_now;
  if (stick_columns)
    for (const char* c : {"stick_throttle_deg", "stick_roll_deg", "stick_pitch_deg", "stick_yaw_deg"})
      columns.push_back({c, 3});

  // Snapshots: the rendering plugin opens and the model loads now (a bad model file is bad
  // input before anything runs); the GL context only at the first snapshot. Rendering reads
  // the state, never writes it. A run without snapshots never opens the plugin.
  std::unique_ptr<SnapshotSink> snapshots;
  if (!sc.snapshots.empty()) snapshots = renderPlugin().snapshots(sc.vehicle, dir.string());

  FlightLog log((dir / "log.csv").string(), vehicle, columns);
  EventLog events((dir / "events.csv").string());
  std::vector<std::string> event_kinds;  // for `when: {after_event: ...}`
  double now_s = 0;
  auto event = [&](const std::string& kind, const std::string& detail) {
    events.append(now_s, kind, detail);
    event_kinds.push_back(kind);
  };
  Commander commander(event);
  FlightRecord record;
  record.samples.reserve(static_cast<size_t>(sc.totalTicks() / per_metric + 2));
  record.channels = vehicle.rotorCount();
  record.cmd.reserve(record.samples.capacity() * record.channels);
  record.omega_radps.reserve(record.samples.capacity() * record.channels);
  RunReport report;

  const int64_t total = sc.totalTicks();
  const int64_t per_row = sc.ticksPerLogRow();
  // What runs every so many ticks, asked each tick without a division (tick_period.h).
  TickPeriod control_due(per_control), row_due(per_row), metric_due(per_metric), wind_due(per_wind);
  const double dt = world.dt_s();
  size_t next_timed = 0;
  std::vector<bool> fired(sc.timeline.size(), false);
  ProgressLine progress(sc.name, options.progress);
  event("start", "vehicle " + sc.vehicle.name + ", seed " + std::to_string(sc.seed));

  // Contact state for touchdown and crash detection.
  const double rest_z = sc.vehicle.collision.bottom_m();
  bool was_in_contact = sc.world.ground && sc.initial.p_WB.z() - rest_z < 2e-3;
  Eigen::Vector3d v_before = sc.initial.v_WB_W;

  // The samples the flight software sees: the sensors' output after the sensor faults.
  // Without sensor simulation the sample columns stay nan.
  SensorSamples seen;
  if (!sc.simulate_sensors) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    seen.imu.gyro_B_radps.setConstant(kNaN);
    seen.imu.accel_B_mps2.setConstant(kNaN);
    seen.mag.mag_B_gauss.setConstant(kNaN);
    seen.baro.baro_alt_m = kNaN;
    seen.gps.position = GeodeticPoint{kNaN, kNaN, kNaN};
  } else {
    seen = sensors.update(0, vehicle.state());
    if (any_faults) faults.corruptSensors(0, &seen);
  }
  const SensorSamples* samples = &seen;
  BodyState current = vehicle.state();  // the state after the last step, read once per tick
  if (estimator) estimator->update(*samples);
  if (external) external->observe(0, *samples);
  std::vector<double> row;
  PhaseTimes unused_phases;
  PhaseTimes& phases = options.phases ? *options.phases : unused_phases;
  PhaseClock clock(options.phases != nullptr);
  hooks.start();
  const auto wall_start = std::chrono::steady_clock::now();
  for (int64_t k = 0;; ++k) {
    now_s = static_cast<double>(k) * dt;
    const BodyState truth = current;
    const Estimate estimate = estimator ? estimator->estimate() : truthEstimate(truth);
    const bool has_estimate = sc.estimator != EstimatorType::kNone;

    // 2. Timeline: timed entries due now (file order), then `when` entries that hold.
    auto fire = [&](size_t i) {
      const TimelineEntry& e = sc.timeline[i];
      fired[i] = true;
      using Kind = TimelineEntry::Kind;
      if (e.kind == Kind::kMotors) {
        commands = e.motors;
        vehicle.setMotorCommands(commands);
        event("motors", joinNumbers(e.motors));
      } else if (e.kind == Kind::kFault) {
        faults.activate(sc.faults[e.index], k);
      } else if (e.kind == Kind::kSnapshot) {
        const SnapshotSpec& spec = sc.snapshots[e.index];
        FrameState frame;
        frame.t_s = now_s;
        frame.p_WB = truth.p_WB;
        frame.q_WB = truth.q_WB;
        for (size_t i = 0; i < vehicle.rotorCount(); ++i)
          frame.rotor_angle_rad.push_back(vehicle.rotor(i).state().angle_rad);
        frame.active_faults = faults.activeDescriptions(k);  // as the log's flags at tick k
        std::string detail = spec.file;
        try {
          snapshots->take(spec, frame);
          detail.append(" (").append(cameraName(spec.camera.kind)).append(" camera)");
          event("snapshot", detail);
        } catch (const RuntimeFailure& failure) {
          // The flight goes on and its outputs are written; the run ends with exit 3.
          detail.append(": ").append(failure.what());
          event("snapshot_failed", detail);
          if (report.exit_code == 0) {
            report.exit_code = 3;
            report.error = "snapshot " + detail;
          }
        }
      } else if (e.kind == Kind::kClearFault) {
        if (faults.clear(e.clear, k) == 0)
          event("rejected", "clear_fault " + e.clear + ": no such active fault");
      } else {
        commander.apply(e.command, estimate);
        if (e.command.kind == Command::Kind::kSticks)
          sticks_now = StickAngles{e.command.throttle_deg, e.command.roll_deg, e.command.pitch_deg,
                                   e.command.yaw_stick_deg};
      }
      double from = 0, to = 0;
      if (commander.takeAltitudeStep(&from, &to)) record.steps.push_back({now_s, from, to});
    };
    while (next_timed < sc.timeline.size() && sc.timeline[next_timed].tick <= k) fire(next_timed++);
    for (size_t i = next_timed; i < sc.timeline.size(); ++i) {
      const TimelineEntry& e = sc.timeline[i];
      if (!fired[i] && e.when && whenHolds(*e.when, truth, event_kinds)) fire(i);
    }
    // Live pilot input, sampled at log ticks, applied when it changes.
    if (const std::optional<StickAngles> pilot = hooks.pilotInput(k); pilot && pilot != sticks_now) {
      Command c;
      c.kind = Command::Kind::kSticks;
      c.throttle_deg = pilot->throttle_deg;
      c.roll_deg = pilot->roll_deg;
      c.pitch_deg = pilot->pitch_deg;
      c.yaw_stick_deg = pilot->yaw_deg;
      commander.apply(c, estimate);
      sticks_now = pilot;
    }

    for (const FaultEvent& f : faults.update(k)) {
      events.append(f.t_s, f.kind, f.detail);
      event_kinds.push_back(f.kind);
      if (f.kind == "fault_on") event_kinds.push_back("fault");
    }

    // 4. Controller at its rate, on the estimate.
    if (controller && control_due.due(k)) {
      // The flight software's motor-failure detection, on ESC speed telemetry.
      for (size_t i = 0; i < vehicle.rotorCount(); ++i) rotor_speeds[i] = vehicle.rotor(i).state().omega_radps;
      if (commander.armed()) {
        for (size_t failed : motor_detector.update(control_dt, commands, rotor_speeds)) {
          const bool reallocated = controller->motorFailed(failed);
          event("motor_failure_detected", "motor " + std::to_string(failed) +
                                              (reallocated ? ", re-allocated over the others" : ""));
        }
      }
      commander.update(control_dt, estimate, was_in_contact);
      if (commander.armed()) {
        if (external) {
          external->setTruth(k, truth, rotor_speeds, true);
          try {
            external->update(commander.setpoint(), estimate, &commands);
          } catch (const RuntimeFailure& e) {
            // The HIL peer never answered: the run ends here (exit 3) with
            // its outputs, the link counters in summary.json among them.
            report.exit_code = 3;
            report.error = e.what();
            break;
          }
        } else {
          controller->update(commander.setpoint(), estimate, &commands);
        }
      } else {
        std::fill(commands.begin(), commands.end(), 0.0);
        controller->reset();
      }
      vehicle.setMotorCommands(commands);
    }

    clock.lap(&phases.controller_s);

    // 7. Log and metrics read the state of this tick.
    const Setpoint& sp = commander.setpoint();
    const bool flying = controller && commander.armed() && sp.mode != Setpoint::Mode::kIdle;
    if (row_due.due(k)) {
      if (diverged(truth)) {
        report.exit_code = 3;
        report.error = "state diverged at t = " + formatNumber(now_s) + " s";
        event("diverged", report.error);
        break;
      }
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      const Eigen::Vector3d est_rpy = has_estimate ? Eigen::Vector3d(eulerFromQuat(estimate.q_WB)) : Eigen::Vector3d::Constant(kNaN);
      const Eigen::Vector3d est_p = has_estimate ? estimate.p_WB : Eigen::Vector3d::Constant(kNaN);
      const Eigen::Vector3d est_v = has_estimate ? estimate.v_WB_W : Eigen::Vector3d::Constant(kNaN);
      const Eigen::Vector3d& gyro = samples->imu.gyro_B_radps;
      const Eigen::Vector3d& accel = samples->imu.accel_B_mps2;
      const Eigen::Vector3d& mag = samples->mag.mag_B_gauss;
      const Eigen::Vector3d& air = vehicle.airVelocity();
      // Without a set point (open loop, disarmed) the set-point columns repeat the truth.
      const Eigen::Vector3d sp_p = flying ? sp.p_W : truth.p_WB;
      const double sp_yaw = flying ? sp.yaw_rad : eulerFromQuat(truth.q_WB)[2];
      row = {gyro.x(), gyro.y(), gyro.z(), accel.x(), accel.y(), accel.z(),
             samples->baro.baro_alt_m, mag.x(), mag.y(), mag.z(),
             samples->gps.position.lat_deg, samples->gps.position.lon_deg, samples->gps.position.alt_m,
             est_p.x(), est_p.y(), est_p.z(), est_v.x(), est_v.y(), est_v.z(),
             radToDeg(est_rpy[0]), radToDeg(est_rpy[1]), radToDeg(est_rpy[2]),
             sp_p.x(), sp_p.y(), sp_p.z(), radToDeg(sp_yaw), air.x(), air.y(), air.z()};
      for (double flag : faults.flagValues(k)) row.push_back(flag);
      if (stick_columns) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        row.insert(row.end(), {sticks_now ? sticks_now->throttle_deg : nan, sticks_now ? sticks_now->roll_deg : nan,
                               sticks_now ? sticks_now->pitch_deg : nan, sticks_now ? sticks_now->yaw_deg : nan});
      }
      log.append(now_s, vehicle, row);
      if (snapshots) snapshots->addTrailPoint(truth.p_WB);
    }
    if (metric_due.due(k)) {
      MetricSample m;
      m.t_s = now_s;
      m.p_WB = truth.p_WB;
      m.v_WB_W = truth.v_WB_W;
      m.rpy_rad = eulerFromQuat(truth.q_WB);
      m.tilt_rad = tiltOf(truth.q_WB);
      m.flying = flying;
      m.sp_p_W = sp.p_W;
      m.sp_yaw_rad = sp.yaw_rad;
      m.yaw_rate_radps = truth.w_WB_B.z();
      m.accel_B_mps2 = samples->imu.accel_B_mps2;
      m.has_estimate = has_estimate;
      m.est_p_WB = estimate.p_WB;
      m.est_attitude_error_rad = estimate.q_WB.angularDistance(truth.q_WB);
      if (estimator) m.gps_fixes_dropped = estimator->position().droppedSamples();
      QUADSIM_DEMAND(commands.size() == record.channels);  // setMotorCommands demands it too
      for (size_t i = 0; i < record.channels; ++i) {
        record.cmd.push_back(commands[i]);
        record.omega_radps.push_back(vehicle.rotor(i).state().omega_radps);
      }
      if (const auto q = controller ? controller->attitudeTarget() : std::nullopt) {
        const Eigen::Vector3d target = eulerFromQuat(*q);
        m.target_roll_rad = target[0];
        m.target_pitch_rad = target[1];
      } else if (sp.mode == Setpoint::Mode::kAttitude) {
        m.target_roll_rad = sp.roll_rad;
        m.target_pitch_rad = sp.pitch_rad;
      }
      record.samples.push_back(std::move(m));
    }
    clock.lap(&phases.logging_s);
    hooks.observe(k, truth, vehicle, was_in_contact);
    if (k == total || (record.crash && sc.end_on_crash)) break;

    // 5.-6. Motors, forces, one Bullet step.
    v_before = truth.v_WB_W;
    if (has_wind && wind_due.due(k))
      vehicle.setAirVelocity(wind.velocity(k / per_wind, truth.p_WB, truth.v_WB_W));
    clock.lap(&phases.wind_s);
    world.step();
    current = vehicle.state();
    clock.lap(&phases.physics_s);
    if (sc.simulate_sensors) {
      if (any_faults) {
        seen = sensors.update(world.tick(), current);
        faults.corruptSensors(world.tick(), &seen);
      } else {
        samples = &sensors.update(world.tick(), current);
      }
    }
    clock.lap(&phases.sensors_s);
    if (estimator) estimator->update(*samples);
    if (external) external->observe(world.tick(), *samples);
    clock.lap(&phases.estimator_s);

    // 7. Contact: touchdown on its onset; a crash on a hard impact or a tilt beyond the limit.
    const bool in_contact = world.inContact(id);
    if (in_contact && !record.crash) {
      const BodyState& after = current;
      const double tilt_deg = radToDeg(tiltOf(after.q_WB));
      const double t_contact = world.time_s();
      if (!was_in_contact) {
        record.touchdowns.push_back({t_contact, v_before.norm(), -v_before.z()});
        now_s = t_contact;
        event("touchdown", "at " + formatNumber(v_before.norm()) + " m/s");
      }
      std::string reason;
      if (!was_in_contact && v_before.norm() > sc.vehicle.crash.impact_speed_mps) {
        reason = "impact at " + formatNumber(v_before.norm()) + " m/s (limit " +
                 formatNumber(sc.vehicle.crash.impact_speed_mps) + ")";
      } else if (tilt_deg > sc.vehicle.crash.tilt_deg) {
        reason = "tilt " + formatNumber(tilt_deg) + " deg on contact (limit " + formatNumber(sc.vehicle.crash.tilt_deg) + ")";
      }
      if (!reason.empty()) {
        record.crash = CrashRecord{t_contact, reason, v_before.norm(), after.w_WB_B.z()};
        now_s = t_contact;
        event("crash", reason);
        commander.disarm("crash");
      }
    }
    was_in_contact = in_contact;
    clock.lap(&phases.physics_s);
    progress.update(static_cast<double>(k) * dt, sc.duration_s, "s");
    hooks.endTick(k);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  progress.finish();
  if (external) external->finish();

  report.ticks = world.tick();
  report.sim_time_s = world.time_s();
  report.wall_time_s = wall_s;
  report.real_time_factor = wall_s > 0 ? report.sim_time_s / wall_s : 0.0;
  report.log_rows = log.rows();
  report.crashed = record.crash.has_value();
  report.pacing = hooks.pacing();

  // Metrics over the whole run, and the expectations.
  nlohmann::json metrics = nlohmann::json::object();
  for (const std::string& name : knownMetrics()) {
    const auto open = name.find("<i>");
    if (open != std::string::npos) {
      for (size_t i = 0; i < vehicle.rotorCount(); ++i) {
        std::string per = name;
        per.replace(open, 3, std::to_string(i));
        metrics[per] = number(computeMetric(per, record, std::nullopt));
      }
      continue;
    }
    const double v = computeMetric(name, record, std::nullopt);
    metrics[name] = isBooleanMetric(name) ? nlohmann::json(v != 0) : number(v);
  }
  nlohmann::json expectations = nlohmann::json::array();
  now_s = world.time_s();
  if (report.exit_code == 0) {
    for (const ExpectationResult& r : checkExpectations(sc.expectations, record)) {
      const Expectation& e = *r.expectation;
      nlohmann::json j = {{"metric", e.metric},
                          {"expected", e.text},
                          {"actual", isBooleanMetric(e.metric) ? nlohmann::json(r.actual != 0) : number(r.actual)},
                          {"passed", r.passed},
                          {"message", r.message},
                          {"where", e.where}};
      if (e.window_s) j["window_s"] = {e.window_s->first, e.window_s->second};
      expectations.push_back(j);
      event(r.passed ? "expectation_passed" : "expectation_failed", r.message);
      if (!r.passed) report.failed_expectations.push_back(e.where + ": " + r.message);
    }
    if (!report.failed_expectations.empty()) report.exit_code = 1;
  }
  event("end", report.exit_code == 3 ? report.error : (report.exit_code == 1 ? "expectation failed" : "ok"));

  const BodyState final_state = vehicle.state();
  const Eigen::Vector3d rpy = eulerFromQuat(final_state.q_WB);
  nlohmann::json motors = nlohmann::json::array();
  for (size_t i = 0; i < vehicle.rotorCount(); ++i)
    motors.push_back(vehicle.rotor(i).state().omega_radps);
  nlohmann::json crash = nullptr;
  if (record.crash) {
    crash = {{"t_s", record.crash->t_s},
             {"reason", record.crash->reason},
             {"impact_speed_mps", record.crash->impact_speed_mps},
             {"yaw_rate_radps", record.crash->yaw_rate_radps}};
  }
  const char* status = report.exit_code == 0 ? "ok" : (report.exit_code == 1 ? "failed" : "error");
  nlohmann::json summary = {
      {"scenario", sc.name},
      {"scenario_file", sc.file},
      {"vehicle", sc.vehicle.name},
      {"vehicle_file", sc.vehicle_file},
      {"seed", sc.seed},
      {"status", status},
      {"exit_code", report.exit_code},
      {"physics_rate_hz", sc.world.rate_hz},
      {"log_rate_hz", sc.log_rate_hz},
      {"ticks", report.ticks},
      {"sim_time_s", report.sim_time_s},
      {"wall_time_s", report.wall_time_s},
      {"real_time_factor", report.real_time_factor},
      {"log_rows", report.log_rows},
      {"events", events.count()},
      {"crashed", report.crashed},
      {"faults", firedFaults(faults)},
      {"crash", crash},
      {"max_altitude_m", metrics["max_altitude_m"]},
      {"metrics", metrics},
      {"expectations", expectations},
      {"final_state",
       {{"position_m", vec(final_state.p_WB)},
        {"velocity_mps", vec(final_state.v_WB_W)},
        {"attitude_deg", {radToDeg(rpy[0]), radToDeg(rpy[1]), radToDeg(rpy[2])}},
        {"rates_radps", vec(final_state.w_WB_B)},
        {"motors_radps", motors}}},
  };
  if (report.exit_code == 3) summary["error"] = report.error;
  summary["home"] = {{"lat_deg", sc.home.lat_deg}, {"lon_deg", sc.home.lon_deg}, {"alt_m", sc.home.alt_m}};
  hooks.addSummary(&summary);
  if (external) summary["link"] = external->counters().toJson();

  OutputFile summary_file((dir / "summary.json").string());
  summary_file.write(summary.dump(2) + "\n");
  // summary.json goes last: its presence says the other files are complete.
  log.commit();
  events.commit();
  summary_file.commit();
  return report;
}

}  // namespace quadsim
