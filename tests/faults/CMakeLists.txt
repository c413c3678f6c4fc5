quadsim_add_test_suite(faults_tests
  fault_spec_test.cc
  motor_fault_test.cc
  sensor_fault_test.cc
  fault_set_test.cc
  link_fault_test.cc
)
target_link_libraries(faults_tests PRIVATE quadsim_faults)
