# Scenario files (DESIGN.md §5): reading and validating them. quadsim-fc reads the same files,
# so this library is apart from the runner.
add_library(quadsim_scenario flight_software.cc scenario.cc)
target_include_directories(quadsim_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_scenario
  PUBLIC quadsim_ardupilot quadsim_px4 quadsim_hil quadsim_faults quadsim_vehicles quadsim_render_spec quadsim_realtime quadsim_config quadsim_engine
  PRIVATE quadsim_warnings)
