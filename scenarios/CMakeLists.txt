add_library(quadsim_scenarios
  commander.cc
  metrics.cc
  progress.cc
  runner.cc
  scenario.cc
)
target_include_directories(quadsim_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_scenarios
  PUBLIC quadsim_vehicles quadsim_engine
  PRIVATE nlohmann_json::nlohmann_json quadsim_warnings)

add_executable(quadsim main.cc)
target_link_libraries(quadsim PRIVATE quadsim_scenarios Boost::program_options quadsim_warnings)

# Every scenario file is a test case: its run must exit 0 (its expectations hold).
file(GLOB_RECURSE QUADSIM_SCENARIO_FILES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")
foreach(scenario ${QUADSIM_SCENARIO_FILES})
  file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${scenario}")
  string(REGEX REPLACE "\\.yaml$" "" name "${rel}")
  add_test(NAME "scenario/${name}"
    COMMAND quadsim run "${scenario}" --quiet --out "${CMAKE_BINARY_DIR}/scenario-runs/${name}")
  set_tests_properties("scenario/${name}" PROPERTIES LABELS scenario)
endforeach()
