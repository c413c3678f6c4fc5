// The flight software a scenario flies with, set up from the scenario in one place for the
// simulator (app/runner) and the reference firmware (fc/): the sensors' context, the
// estimator and the built-in controllers.
#pragma once

#include <memory>
#include <optional>

#include "app/scenario/scenario.h"
#include "engine/control/controller.h"
#include "engine/estimation/estimator.h"
#include "engine/sensors/sensor_context.h"

namespace quadsim {

/// The physics rate, seed, home and gravity the sensors (and the estimator) work with.
SensorContext sensorContext(const ScenarioConfig& sc);

/// The estimator of `estimator: complementary` (null for `none` and `truth`): started at the
/// scenario's initial position, with the vehicle's drag for the attitude filter and GPS
/// weights for the scenario's receiver.
std::unique_ptr<Estimator> makeEstimator(const ScenarioConfig& sc);

/// A built-in controller (cascaded or pd; null for open loop and external) for the vehicle,
/// at its default rate or at `rate_hz`.
std::unique_ptr<Controller> makeBuiltInController(ControllerType type, const VehicleConfig& vehicle,
                                                  std::optional<double> rate_hz = std::nullopt);

}  // namespace quadsim
