# One GoogleTest executable per module folder; every test case is a ctest case (label unit).
include(GoogleTest)

function(quadsim_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE quadsim_scenarios quadsim_vehicles quadsim_engine
    GTest::gtest_main nlohmann_json::nlohmann_json quadsim_warnings)
  target_compile_definitions(${name} PRIVATE
    QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QUADSIM_BINARY="$<TARGET_FILE:quadsim>")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(vehicles)
add_subdirectory(faults)
add_subdirectory(scenarios)
add_subdirectory(realtime)
add_subdirectory(hil)
add_subdirectory(render)
