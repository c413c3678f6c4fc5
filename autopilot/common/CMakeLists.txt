# What every autopilot backend shares: the firmware process quadsim starts, and the timeline's
# commands on a ground-station session.
add_library(quadsim_autopilot_common child_process.cc gcs_commands.cc)
target_include_directories(quadsim_autopilot_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_autopilot_common
  PUBLIC quadsim_mavlink quadsim_engine nlohmann_json::nlohmann_json PRIVATE quadsim_warnings)
