# Real time and interop outputs (DESIGN.md §6): pacing, FlightGear native-fdm, joystick.
add_library(quadsim_realtime
  fg_net_fdm.cc
  flightgear_output.cc
  flightgear_state.cc
  joystick.cc
  pacer.cc
  realtime_config.cc
  udp_sender.cc
)
target_include_directories(quadsim_realtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_realtime PUBLIC quadsim_engine PRIVATE quadsim_warnings)
