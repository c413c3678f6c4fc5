# The install as a user meets it (label install, in every plain ctest): `cmake --install` into
# a fresh prefix, the installed quadsim run from elsewhere, and a project outside the tree that
# find_package(quadsim)s the engine (consumer/). It reads the build as it stands, so build first.
# Not in sanitizer builds: their libraries need the sanitizer runtime the consumer does not link.
if(NOT QUADSIM_SANITIZE)
  add_test(NAME install/prefix
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install/prefix PROPERTIES LABELS install)
endif()
