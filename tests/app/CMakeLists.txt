quadsim_add_test_suite(app_tests
  scenario_test.cc
  cli_test.cc
  flight_test.cc
  campaign_test.cc
  run_outputs_test.cc
  bad_input_corpus_test.cc
  autopilot_commands_test.cc
)
add_dependencies(app_tests quadsim)
