# quadsim-fc: the reference external flight controller for the HIL link (README, HIL).
add_executable(quadsim-fc quadsim_fc.cc flight_computer.cc)
target_link_libraries(quadsim-fc PRIVATE quadsim_scenario quadsim_hil Boost::program_options quadsim_warnings)
install(TARGETS quadsim-fc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
