# The README's examples run (tests/docs/readme_examples_test.py): scenarios fly and pass,
# vehicle files check, named files exist, shown verbs answer --help.
add_test(NAME docs/readme_examples
  COMMAND ${QUADSIM_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/readme_examples_test.py"
          $<TARGET_FILE:quadsim> "${PROJECT_SOURCE_DIR}/README.md")
set_tests_properties(docs/readme_examples PROPERTIES LABELS unit)
