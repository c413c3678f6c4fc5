# The HIL link (DESIGN.md §6): protocols (quadsim_hil.h, C99, shared with firmware), UDP
# and serial transports, and the `external` controller the runner flies with.
add_library(quadsim_hil
  external_controller.cc
  link_config.cc
  link_counters.cc
  transport.cc
)
target_include_directories(quadsim_hil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_hil
  PUBLIC quadsim_faults quadsim_engine nlohmann_json::nlohmann_json
  PRIVATE quadsim_warnings)
