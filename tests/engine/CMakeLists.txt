quadsim_add_test_suite(engine_tests
  config_node_test.cc
  mixer_test.cc
  rotor_test.cc
  world_test.cc
  rk4_crosscheck_test.cc
)
