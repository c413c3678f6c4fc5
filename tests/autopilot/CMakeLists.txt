quadsim_add_test_suite(autopilot_test mavlink_test.cc mavlink_parser_test.cc)
target_link_libraries(autopilot_test PRIVATE quadsim_mavlink)

# Against an independent implementation, the npm package node-mavlink (node/): installed into
# the build tree by the test itself; skipped (77) without node, npm or the registry.
add_executable(mavlink_node_crosscheck mavlink_node_crosscheck.cc)
target_link_libraries(mavlink_node_crosscheck PRIVATE quadsim_mavlink quadsim_warnings)
add_test(NAME autopilot/mavlink_node_crosscheck
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node_crosscheck.sh $<TARGET_FILE:mavlink_node_crosscheck>
          ${CMAKE_CURRENT_SOURCE_DIR}/node ${CMAKE_CURRENT_BINARY_DIR}/node)
set_tests_properties(autopilot/mavlink_node_crosscheck PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
