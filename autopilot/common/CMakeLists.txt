# What every autopilot backend shares: the firmware process quadsim starts.
add_library(quadsim_autopilot_common child_process.cc)
target_include_directories(quadsim_autopilot_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_autopilot_common PUBLIC quadsim_engine PRIVATE quadsim_warnings)
