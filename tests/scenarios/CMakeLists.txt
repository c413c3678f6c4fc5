quadsim_add_test_suite(scenarios_tests
  scenario_test.cc
  cli_test.cc
  metrics_test.cc
  commander_test.cc
  flight_test.cc
  campaign_test.cc
)
add_dependencies(scenarios_tests quadsim)
