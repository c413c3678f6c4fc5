quadsim_add_test_suite(realtime_tests
  flightgear_test.cc
  joystick_test.cc
  pacer_test.cc
)
target_link_libraries(realtime_tests PRIVATE quadsim_realtime)
add_dependencies(realtime_tests quadsim)
