# The simulation core, one library per concern, dependencies pointing down (DESIGN.md §1):
#   core <- physics <- sensors <- estimation <- control <- sim,  and  core <- config.
# Each folder states what it links in its own CMakeLists.txt; tests/architecture checks that
# no file includes a header of a layer above its own.

# Every engine library is position-independent so the rendering plugin (render/CMakeLists.txt)
# can link the parts it uses; no semantic interposition keeps calls inside the engine direct.
function(quadsim_engine_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(ARG_SOURCES)
    add_library(${name} ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} quadsim_warnings)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(physics)
add_subdirectory(sensors)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)

# All of the engine, for programs and tests that use every layer.
add_library(quadsim_engine INTERFACE)
target_link_libraries(quadsim_engine INTERFACE quadsim_sim quadsim_config)
