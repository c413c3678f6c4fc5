quadsim_add_test_suite(vehicles_tests
  vehicle_file_test.cc
)
