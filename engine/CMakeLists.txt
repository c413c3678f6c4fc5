add_library(quadsim_engine
  config_node.cc
  errors.cc
  flight_log.cc
  mixer.cc
  output_file.cc
  rotor.cc
  vehicle.cc
  world.cc
)
target_include_directories(quadsim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_engine
  PUBLIC PkgConfig::BULLET Eigen3::Eigen yaml-cpp
  PRIVATE quadsim_warnings)
