#include "app/scenario/flight_software.h"

#include "engine/control/cascaded_controller.h"
#include "engine/control/pd_controller.h"

namespace quadsim {

SensorContext sensorContext(const ScenarioConfig& sc) {
  SensorContext c;
  c.physics_rate_hz = sc.world.rate_hz;
  c.scenario_seed = sc.seed;
  c.home = sc.home;
  c.gravity_mps2 = sc.world.gravity_mps2;
  c.config_file = sc.file;
  return c;
}

std::unique_ptr<Estimator> makeEstimator(const ScenarioConfig& sc) {
  if (sc.estimator != EstimatorType::kComplementary) return nullptr;
  EstimatorConfig ec;
  ec.initial_p_WB = sc.initial.p_WB;
  ec.attitude.drag_per_s = (sc.vehicle.drag_linear_Nspm.head<2>() / sc.vehicle.mass_kg).eval();
  ec.position.setGpsWeights(sc.sensors.gps);
  return std::make_unique<Estimator>(ec, sensorContext(sc), sc.sensors.mag.field);
}

std::unique_ptr<Controller> makeBuiltInController(ControllerType type, const VehicleConfig& vehicle,
                                                  std::optional<double> rate_hz) {
  switch (type) {
    case ControllerType::kCascaded: {
      CascadedConfig c;
      if (rate_hz) c.rate_hz = *rate_hz;
      return std::make_unique<CascadedController>(vehicle, c);
    }
    case ControllerType::kPd: {
      PdConfig c;
      if (rate_hz) c.rate_hz = *rate_hz;
      return std::make_unique<PdController>(vehicle, c);
    }
    case ControllerType::kOpenLoop:
    case ControllerType::kExternal:
    case ControllerType::kArduPilot:
    case ControllerType::kPx4:
      return nullptr;
  }
  return nullptr;
}

}  // namespace quadsim
