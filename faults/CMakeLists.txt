add_library(quadsim_faults
  fault_spec.cc
  motor_fault.cc
  sensor_fault.cc
  link_fault.cc
  fault_set.cc
)
target_include_directories(quadsim_faults PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_faults PUBLIC quadsim_engine PRIVATE quadsim_warnings)
