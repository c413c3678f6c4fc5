add_library(quadsim_scenarios
  campaign.cc
  campaign_plan.cc
  commander.cc
  metrics.cc
  progress.cc
  progress_bar.cc
  replay.cc
  runner.cc
  scenario.cc
  tick_hooks.cc
)
target_include_directories(quadsim_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_scenarios
  PUBLIC quadsim_hil quadsim_faults quadsim_vehicles quadsim_render_loader quadsim_engine quadsim_realtime nlohmann_json::nlohmann_json
  PRIVATE quadsim_warnings)

add_executable(quadsim main.cc)
target_link_libraries(quadsim PRIVATE quadsim_scenarios Boost::program_options quadsim_warnings)

# Every scenario file is a test case: its run must exit 0 (its expectations hold).
# Campaign plans (campaigns/) are not scenarios: each gets a test that validates every case.
file(GLOB_RECURSE QUADSIM_SCENARIO_FILES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")
list(FILTER QUADSIM_SCENARIO_FILES EXCLUDE REGEX "/campaigns/")
file(GLOB QUADSIM_CAMPAIGN_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/campaigns/*.yaml")
foreach(plan ${QUADSIM_CAMPAIGN_FILES})
  get_filename_component(name "${plan}" NAME_WE)
  add_test(NAME "campaign/${name}" COMMAND quadsim campaign "${plan}" --list)
  set_tests_properties("campaign/${name}" PROPERTIES LABELS scenario)
endforeach()
foreach(scenario ${QUADSIM_SCENARIO_FILES})
  file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${scenario}")
  string(REGEX REPLACE "\\.yaml$" "" name "${rel}")
  add_test(NAME "scenario/${name}"
    COMMAND quadsim run "${scenario}" --quiet --out "${CMAKE_BINARY_DIR}/scenario-runs/${name}")
  set_tests_properties("scenario/${name}" PROPERTIES LABELS scenario)
endforeach()
