# The MAVLink codec (mavlink_*_test.cc), PX4's simulator link and ArduPilot's JSON backend:
# the wire format and frames, each controller against a fake firmware in the test (label
# unit), and the real PX4 and arducopter when QUADSIM_PX4_DIR / QUADSIM_ARDUPILOT_DIR are
# set (label autopilot; skipped, exit 77, without them).
quadsim_add_test_suite(autopilot_test mavlink_test.cc mavlink_parser_test.cc
  ardupilot_json_test.cc ardupilot_config_test.cc ardupilot_controller_test.cc gcs_session_test.cc
  iris_motor_order_test.cc px4_controller_test.cc)
target_link_libraries(autopilot_test PRIVATE quadsim_mavlink quadsim_ardupilot quadsim_px4)
add_dependencies(autopilot_test quadsim)

# Against an independent implementation, the npm package node-mavlink (node/): installed into
# the build tree by the test itself; skipped (77) without node, npm or the registry.
add_executable(mavlink_node_crosscheck mavlink_node_crosscheck.cc)
target_link_libraries(mavlink_node_crosscheck PRIVATE quadsim_mavlink quadsim_warnings)
add_test(NAME autopilot/mavlink_node_crosscheck
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node_crosscheck.sh $<TARGET_FILE:mavlink_node_crosscheck>
          ${CMAKE_CURRENT_SOURCE_DIR}/node ${CMAKE_CURRENT_BINARY_DIR}/node)
set_tests_properties(autopilot/mavlink_node_crosscheck PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

add_test(NAME autopilot/ardupilot_sitl_ground
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ardupilot_sitl.sh $<TARGET_FILE:quadsim>
          ${CMAKE_CURRENT_SOURCE_DIR}/ardupilot_ground.yaml ${CMAKE_BINARY_DIR}/autopilot-runs/ardupilot_ground)
set_tests_properties(autopilot/ardupilot_sitl_ground PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 120)

add_test(NAME autopilot/px4_sitl_ground
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/px4_sitl.sh $<TARGET_FILE:quadsim>
          ${CMAKE_CURRENT_SOURCE_DIR}/px4_ground.yaml ${CMAKE_BINARY_DIR}/autopilot-runs/px4_ground)
set_tests_properties(autopilot/px4_sitl_ground PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 180)

# The ArduPilot suite (scenarios/ardupilot/, left out of the scenario/ cases): each flown by the
# real arducopter, instance i (UDP 9002 + 10 i, TCP 5760 + 10 i) apart from the others.
set(ardupilot_instance 1)
file(GLOB ardupilot_scenarios CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/ardupilot/*.yaml")
foreach(scenario ${ardupilot_scenarios})
  get_filename_component(name "${scenario}" NAME_WE)
  add_test(NAME autopilot/ardupilot/${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/autopilot_flight.sh $<TARGET_FILE:quadsim> ${scenario}
            ${CMAKE_BINARY_DIR}/autopilot-runs/ardupilot/${name} ${ardupilot_instance} QUADSIM_ARDUPILOT_DIR)
  set_tests_properties(autopilot/ardupilot/${name} PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 180)
  math(EXPR ardupilot_instance "${ardupilot_instance} + 1")
endforeach()

# The PX4 suite (scenarios/px4/), each flown by the real PX4, instance i = 1..6 (simulator TCP
# 4560 + i, offboard UDP 14540 + i / 14580 + i) apart from the others and the ground test (7).
set(px4_instance 1)
file(GLOB px4_scenarios CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/px4/*.yaml")
foreach(scenario ${px4_scenarios})
  get_filename_component(name "${scenario}" NAME_WE)
  add_test(NAME autopilot/px4/${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/autopilot_flight.sh $<TARGET_FILE:quadsim> ${scenario}
            ${CMAKE_BINARY_DIR}/autopilot-runs/px4/${name} ${px4_instance} QUADSIM_PX4_DIR)
  set_tests_properties(autopilot/px4/${name} PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 180)
  math(EXPR px4_instance "${px4_instance} + 1")
endforeach()

# A second ground station (node-mavlink on UDP 14550) watches a quadsim-driven PX4 flight.
add_test(NAME autopilot/px4_second_gcs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/px4_second_gcs.sh $<TARGET_FILE:quadsim>
          ${PROJECT_SOURCE_DIR}/scenarios/px4/takeoff_hover_land.yaml ${CMAKE_CURRENT_SOURCE_DIR}/node
          ${CMAKE_CURRENT_BINARY_DIR}/second-gcs)
set_tests_properties(autopilot/px4_second_gcs PROPERTIES LABELS autopilot SKIP_RETURN_CODE 77 TIMEOUT 180)
