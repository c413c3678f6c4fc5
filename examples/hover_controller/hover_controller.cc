// A flight controller of your own, flown in-process: the minimal example of quadsim's C++
// Controller interface (engine/control/controller.h). It reads a scenario file, builds the
// Simulation as `quadsim run` does but with ExampleController in place of the built-in
// one, flies it and judges the scenario's own expectations. Exit 0 when they all hold, 1
// when one fails, 2 on bad input.
//
//   build/examples/hover_controller/hover_controller examples/hover_controller/hover.yaml
//
// ExampleController is deliberately small: position PD -> attitude and thrust, attitude PD
// -> body torques, quadsim's Mixer -> throttles. Replace update() with your own law.
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <vector>

#include "app/scenario/flight_software.h"
#include "app/scenario/scenario.h"
#include "engine/control/controller.h"
#include "engine/control/mixer.h"
#include "engine/core/errors.h"
#include "engine/core/euler.h"
#include "engine/sim/metrics.h"
#include "engine/sim/recorders.h"
#include "engine/sim/simulation.h"
#include "vehicles/airframe_builder.h"

namespace {

using Eigen::Vector3d;

class ExampleController : public quadsim::Controller {
 public:
  explicit ExampleController(const quadsim::VehicleConfig& vehicle, double gravity_mps2)
      : mixer_(vehicle), mass_kg_(vehicle.mass_kg), inertia_kgm2_(vehicle.inertia_kgm2.diagonal()), g_mps2_(gravity_mps2) {}

  double rate_hz() const override { return 250; }  // must divide the physics rate
  void reset() override {}

  void update(const quadsim::Setpoint& sp, const quadsim::Estimate& est, std::vector<double>* sigma) override {
    if (sp.mode != quadsim::Setpoint::Mode::kPosition) {  // idle (and, here, sticks): motors off
      std::fill(sigma->begin(), sigma->end(), 0.0);
      return;
    }
    // Position loop: the acceleration that brings the vehicle to the set point (world ENU),
    // natural frequency 1.5 rad/s horizontally, 2 rad/s vertically, damping about 0.9.
    const Vector3d e_p = sp.p_W - est.p_WB;
    const Vector3d e_v = sp.v_ff_W - est.v_WB_W;
    Vector3d a_W(2.25 * e_p.x() + 2.7 * e_v.x(), 2.25 * e_p.y() + 2.7 * e_v.y(), 4.0 * e_p.z() + 3.6 * e_v.z());
    // In the heading frame, a forward acceleration needs pitch > 0 (nose down, FLU) and a
    // leftward one roll < 0; small angles, limited to 25 deg of tilt.
    const double c = std::cos(sp.yaw_rad), s = std::sin(sp.yaw_rad);
    const double a_fwd = c * a_W.x() + s * a_W.y(), a_left = -s * a_W.x() + c * a_W.y();
    const double limit_rad = quadsim::degToRad(25);
    const double pitch_rad = std::clamp(a_fwd / g_mps2_, -limit_rad, limit_rad);
    const double roll_rad = std::clamp(-a_left / g_mps2_, -limit_rad, limit_rad);
    target_ = quadsim::quatFromEuler(roll_rad, pitch_rad, sp.yaw_rad);

    // Attitude loop on the Euler errors: 15 rad/s, damping 0.8, torques scaled by inertia.
    const Vector3d euler = quadsim::eulerFromQuat(est.q_WB);  // roll, pitch, yaw
    Vector3d e_att(roll_rad - euler.x(), pitch_rad - euler.y(), std::remainder(sp.yaw_rad - euler.z(), 2 * M_PI));
    e_att.z() *= 0.2;  // yaw gently: it shares the rotors' drag torque with nothing else
    const Vector3d tau_B = inertia_kgm2_.cwiseProduct(225.0 * e_att - 24.0 * est.w_WB_B);

    // Thrust along the tilted body z that gives the vertical acceleration asked for.
    const double tilt_cos = std::max(0.5, std::cos(euler.x()) * std::cos(euler.y()));
    const double thrust_N = mass_kg_ * (g_mps2_ + a_W.z()) / tilt_cos;
    mixer_.mix(std::max(0.0, thrust_N), tau_B, sigma);
  }

  // The attitude asked for: quadsim measures rms_roll_error_deg and rms_pitch_error_deg
  // against it, and logs it as sp_roll_deg and sp_pitch_deg.
  std::optional<Eigen::Quaterniond> attitudeTarget() const override { return target_; }

 private:
  quadsim::Mixer mixer_;
  double mass_kg_;
  Vector3d inertia_kgm2_;
  double g_mps2_;
  Eigen::Quaterniond target_ = Eigen::Quaterniond::Identity();
};

quadsim::SimulationConfig simulationConfig(const quadsim::ScenarioConfig& sc) {
  quadsim::SimulationConfig c;
  c.world = sc.world;
  c.seed = sc.seed;
  c.total_ticks = sc.totalTicks();
  c.end_on_crash = sc.end_on_crash;
  c.wind = sc.wind;
  c.timeline = sc.timeline;
  return c;
}

// Flies the scenario with ExampleController; returns the number of failed expectations.
size_t fly(const quadsim::ScenarioConfig& sc) {
  quadsim::Simulation sim(simulationConfig(sc));
  quadsim::VehicleSetup v;
  v.name = sc.vehicle.name;
  v.sensors = sc.sensors;
  v.sensor_context = quadsim::sensorContext(sc);
  v.estimator = quadsim::makeEstimator(sc);  // the scenario's estimator: the controller flies on its estimate
  v.controller = std::make_unique<ExampleController>(sc.vehicle, sc.world.gravity_mps2);
  v.initial = sc.initial;
  v.initial_omega_radps = sc.initial_omega_radps;
  v.start_flying = sc.start_flying;
  sim.addVehicle(quadsim::buildVehicle(sc.vehicle, sim.world().dt_s()), std::move(v));

  std::vector<quadsim::MetricQuery> queries;
  for (const quadsim::Expectation& e : sc.expectations) queries.push_back({e.metric, e.window_s});
  quadsim::MetricsRecorder metrics(sim, quadsim::kMetricRate_hz, queries);
  sim.addObserver(&metrics);
  sim.run();

  const quadsim::BodyState& end = sim.vehicle(0).truth();
  std::printf("%s with ExampleController: %.2f s flown, ends at (%.3f, %.3f, %.3f) m\n", sc.name.c_str(),
              sim.time_s(), end.p_WB.x(), end.p_WB.y(), end.p_WB.z());
  size_t failed = 0;
  for (const quadsim::ExpectationResult& r : quadsim::checkExpectations(sc.expectations, metrics.values(sim))) {
    std::printf("  %s %s\n", r.passed ? "pass" : "FAIL", r.message.c_str());
    failed += r.passed ? 0 : 1;
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hover_controller SCENARIO\n");
    return 2;
  }
  try {
    return fly(quadsim::loadScenario(argv[1], {})) == 0 ? 0 : 1;
  } catch (const quadsim::InputError& e) {
    std::fprintf(stderr, "hover_controller: %s\n", e.what());
    return 2;
  }
}
