# The simulation core, one library per concern, dependencies pointing down (DESIGN.md §1):
#   core <- physics <- sensors <- estimation <- control <- sim,  and  core <- config.
# Each folder states what it links in its own CMakeLists.txt; tests/architecture checks that
# no file includes a header of a layer above its own.

# Every engine library is position-independent so the rendering plugin (render/CMakeLists.txt)
# can link the parts it uses; no semantic interposition keeps calls inside the engine direct.
#
# Each library is installed and exported as quadsim::<layer> (quadsim_physics is
# quadsim::physics), with the folder's headers as its header set: installed under
# include/quadsim/ so that "engine/core/errors.h" includes the same way outside the tree.
function(quadsim_engine_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
  if(ARG_SOURCES)
    add_library(${name} ${ARG_SOURCES})
    set(scope PUBLIC)
    # The warnings target is this build's own: installed libraries do not carry it.
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC}
                          PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:quadsim_warnings>)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
  else()
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC})
  endif()
  target_sources(${name} ${scope} FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES ${headers})
  quadsim_export_engine_target(${name})
endfunction()

# Installs and exports an engine target under its layer name (quadsim_sim: quadsim::sim).
function(quadsim_export_engine_target name)
  string(REGEX REPLACE "^quadsim_" "" layer ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${layer})
  add_library(quadsim::${layer} ALIAS ${name})
  install(TARGETS ${name} EXPORT quadsimTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          FILE_SET HEADERS DESTINATION ${QUADSIM_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(physics)
add_subdirectory(sensors)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)

# All of the engine, for programs and tests that use every layer (quadsim::engine).
add_library(quadsim_engine INTERFACE)
target_link_libraries(quadsim_engine INTERFACE quadsim_sim quadsim_config)
quadsim_export_engine_target(quadsim_engine)
