# An in-process controller of your own (README "Controllers"): built with the project and run
# by ctest as examples/hover_controller, which fails when its scenario's expectations do not hold.
add_executable(hover_controller hover_controller.cc)
target_link_libraries(hover_controller PRIVATE quadsim_scenario quadsim_vehicles quadsim_engine quadsim_warnings)
add_test(NAME examples/hover_controller
         COMMAND hover_controller "${CMAKE_CURRENT_SOURCE_DIR}/hover.yaml")
set_tests_properties(examples/hover_controller PROPERTIES LABELS unit)
