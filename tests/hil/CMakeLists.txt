quadsim_add_test_suite(hil_test hil_protocol_test.cc hil_link_test.cc hil_transport_test.cc hil_controller_test.cc
  ${PROJECT_SOURCE_DIR}/fc/flight_computer.cc)
target_link_libraries(hil_test PRIVATE quadsim_hil)
target_compile_definitions(hil_test PRIVATE QUADSIM_FC_BINARY="$<TARGET_FILE:quadsim-fc>")
add_dependencies(hil_test quadsim quadsim-fc)

# The demo flight through the link, as a user runs it (label scenario: release build only,
# like the scenario files): takeoff_hover_land with quadsim-fc, each protocol, UDP and pty.
set(fly ${CMAKE_CURRENT_SOURCE_DIR}/fly_with_fc.sh)
set(demo ${PROJECT_SOURCE_DIR}/scenarios/takeoff_hover_land.yaml)
foreach(case "udp;raw" "udp;framed" "pty;framed" "pty;ascii")
  list(GET case 0 transport)
  list(GET case 1 protocol)
  add_test(NAME "hil/takeoff_hover_land_${transport}_${protocol}"
    COMMAND ${fly} $<TARGET_FILE:quadsim> $<TARGET_FILE:quadsim-fc> ${demo}
            ${CMAKE_BINARY_DIR}/hil-runs/${transport}_${protocol} ${transport} ${protocol})
  set_tests_properties("hil/takeoff_hover_land_${transport}_${protocol}" PROPERTIES LABELS scenario TIMEOUT 300)
endforeach()

# The protocol header as strict C99, the way firmware includes it.
enable_language(C)
add_executable(hil_c99_test quadsim_hil_c99_test.c)
target_include_directories(hil_c99_test PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(hil_c99_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(hil_c99_test PRIVATE -pedantic)
target_link_libraries(hil_c99_test PRIVATE quadsim_warnings m)
add_test(NAME hil/quadsim_hil_c99 COMMAND hil_c99_test)
set_tests_properties(hil/quadsim_hil_c99 PROPERTIES LABELS unit)
