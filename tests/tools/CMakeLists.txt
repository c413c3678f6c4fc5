# tools/plot.py on synthetic run folders, with Debian's python3-matplotlib (hence
# /usr/bin/python3); exit 77 = skipped when matplotlib is not installed.
add_test(NAME tools.plot_py COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py)
set_tests_properties(tools.plot_py PROPERTIES LABELS tools SKIP_RETURN_CODE 77
  ENVIRONMENT "QUADSIM_PLOT_PY=${PROJECT_SOURCE_DIR}/tools/plot.py")
