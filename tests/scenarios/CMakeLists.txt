quadsim_add_test_suite(scenarios_tests
  scenario_test.cc
  cli_test.cc
)
add_dependencies(scenarios_tests quadsim)
