# quadsim as ArduPilot SITL's JSON physics backend: servo packets in, state lines out, and
# optionally the arducopter process itself.
add_library(quadsim_ardupilot
  ardupilot_config.cc
  ardupilot_controller.cc
  firmware_process.cc
  json_backend.cc
)
target_include_directories(quadsim_ardupilot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_ardupilot
  PUBLIC quadsim_mavlink quadsim_autopilot_common quadsim_hil quadsim_config quadsim_engine nlohmann_json::nlohmann_json
  PRIVATE quadsim_warnings)
