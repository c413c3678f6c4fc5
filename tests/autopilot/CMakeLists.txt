# ArduPilot's JSON backend: the wire format and frames, the controller against a fake SITL
# in the test (label unit), and the real arducopter when QUADSIM_ARDUPILOT_DIR is set
# (label autopilot; skipped, exit 77, without it).
quadsim_add_test_suite(autopilot_test ardupilot_json_test.cc ardupilot_config_test.cc ardupilot_controller_test.cc)
target_link_libraries(autopilot_test PRIVATE quadsim_ardupilot)
add_dependencies(autopilot_test quadsim)

add_test(NAME autopilot/ardupilot_sitl_ground
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ardupilot_sitl.sh $<TARGET_FILE:quadsim>
          ${CMAKE_CURRENT_SOURCE_DIR}/ardupilot_ground.yaml ${CMAKE_BINARY_DIR}/autopilot-runs/ardupilot_ground)
set_tests_properties(autopilot/ardupilot_sitl_ground PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 120)
