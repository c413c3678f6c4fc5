add_library(quadsim_engine
  altitude_filter.cc
  attitude_filter.cc
  axis_kalman_filter.cc
  barometer.cc
  cascaded_controller.cc
  config_node.cc
  dryden.cc
  errors.cc
  estimator.cc
  flight_log.cc
  geodetic.cc
  gps.cc
  imu.cc
  magnetometer.cc
  mixer.cc
  motor_failure_detector.cc
  noise.cc
  output_file.cc
  pd_controller.cc
  position_filter.cc
  rotor.cc
  sensor_context.cc
  sensors.cc
  vehicle.cc
  wind.cc
  world.cc
)
target_include_directories(quadsim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_engine
  PUBLIC PkgConfig::BULLET Eigen3::Eigen yaml-cpp
  PRIVATE quadsim_warnings)
# Position-independent so the rendering plugin (render/CMakeLists.txt) can link the parts it
# uses; no semantic interposition keeps the calls inside the engine as direct as without.
set_target_properties(quadsim_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(quadsim_engine PRIVATE -fno-semantic-interposition)
