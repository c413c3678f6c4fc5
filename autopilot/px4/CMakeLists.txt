# quadsim as the simulator PX4 SITL's simulator_mavlink connects to: HIL_SENSOR and HIL_GPS
# out, HIL_ACTUATOR_CONTROLS in, in lockstep; optionally the PX4 process itself.
add_library(quadsim_px4
  hil_messages.cc
  px4_config.cc
  px4_controller.cc
  px4_process.cc
  tcp_server.cc
)
target_include_directories(quadsim_px4 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_px4
  PUBLIC quadsim_mavlink quadsim_autopilot_common quadsim_hil quadsim_config quadsim_engine nlohmann_json::nlohmann_json
  PRIVATE quadsim_warnings)
