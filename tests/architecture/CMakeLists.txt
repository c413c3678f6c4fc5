# Architecture rules checked on the source tree (DESIGN.md §1, STYLE.md), each with a
# self-test on synthetic trees that must fail. Python from Debian (tools/debian-packages.txt).
find_program(QUADSIM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(QUADSIM_PYTHON3 python3 REQUIRED)

set(tools "${PROJECT_SOURCE_DIR}/tools")
add_test(NAME architecture/layers
  COMMAND ${QUADSIM_PYTHON3} "${tools}/check_layers.py" "${PROJECT_SOURCE_DIR}")
add_test(NAME architecture/layers_selftest
  COMMAND ${QUADSIM_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py")
add_test(NAME architecture/function_lengths
  COMMAND ${QUADSIM_PYTHON3} "${tools}/function_lengths.py" --check --limit 120
          --allow "${CMAKE_CURRENT_SOURCE_DIR}/long_functions.txt" "${PROJECT_SOURCE_DIR}")
add_test(NAME architecture/function_lengths_selftest
  COMMAND ${QUADSIM_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/function_lengths_test.py")
set_tests_properties(architecture/layers architecture/layers_selftest
  architecture/function_lengths architecture/function_lengths_selftest
  PROPERTIES LABELS architecture)
