quadsim_add_test_suite(realtime_tests
  fg_aircraft_check.cc
  flightgear_aircraft_test.cc
  flightgear_test.cc
  joystick_test.cc
  pacer_test.cc
)
target_link_libraries(realtime_tests PRIVATE quadsim_realtime)
add_dependencies(realtime_tests quadsim)
