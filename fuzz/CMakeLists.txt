# Fuzz targets of every parser quadsim runs on outside input (docs/fuzzing.md). Each
# <target>.cc defines LLVMFuzzerTestOneInput and aborts on a defect (fuzz_support.h).
#
# - QUADSIM_FUZZ=ON (clang, build-fuzz/, `make fuzz`): fuzz_<target>, libFuzzer under
#   AddressSanitizer + UndefinedBehaviorSanitizer.
# - Every build: fuzz_replay_<target>, the same source with a small main that runs every
#   file of fuzz/corpus/<target>/ and fuzz/regressions/<target>/ once; a ctest case
#   (label unit), so the release and ASan runs of `make check` replay them without clang.
set(QUADSIM_FUZZ_TARGETS
  scenario vehicle campaign_plan set_override
  hil_framed hil_raw hil_ascii serial_framer mavlink ardupilot_servo)

add_library(quadsim_fuzz_support STATIC fuzz_support.cc)
target_include_directories(quadsim_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_fuzz_support PUBLIC quadsim_config PRIVATE quadsim_warnings)
target_compile_definitions(quadsim_fuzz_support PRIVATE QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What each target parses with.
set(fuzz_libs_scenario quadsim_scenario)
set(fuzz_libs_vehicle quadsim_vehicles)
set(fuzz_libs_campaign_plan quadsim_app)
set(fuzz_libs_set_override quadsim_scenario)
set(fuzz_libs_hil_framed "")
set(fuzz_libs_hil_raw "")
set(fuzz_libs_hil_ascii "")
set(fuzz_libs_serial_framer quadsim_hil)
set(fuzz_libs_mavlink quadsim_mavlink)
set(fuzz_libs_ardupilot_servo quadsim_ardupilot)

# The shipped files that seed each target too (shipped-seeds.txt: "<target> <folder>").
file(STRINGS shipped-seeds.txt seed_lines REGEX "^[a-z_]+ ")
foreach(line ${seed_lines})
  string(REPLACE " " ";" pair "${line}")
  list(GET pair 0 t)
  list(GET pair 1 folder)
  list(APPEND fuzz_shipped_${t} "${PROJECT_SOURCE_DIR}/${folder}")
endforeach()

foreach(t ${QUADSIM_FUZZ_TARGETS})
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}" ${fuzz_shipped_${t}})
  set(regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}")
  if(QUADSIM_FUZZ)
    add_executable(fuzz_${t} ${t}.cc)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(exe fuzz_${t})
  else()
    add_executable(fuzz_replay_${t} ${t}.cc replay_main.cc)
    add_test(NAME fuzz/${t}_replay COMMAND fuzz_replay_${t} ${corpus} ${regressions})
    set_tests_properties(fuzz/${t}_replay PROPERTIES LABELS unit)
    set(exe fuzz_replay_${t})
  endif()
  target_link_libraries(${exe} PRIVATE quadsim_fuzz_support ${fuzz_libs_${t}} quadsim_warnings)
  target_compile_definitions(${exe} PRIVATE QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The generator of the link corpora (frames made by the project's own encoders; fuzz/README.md).
if(NOT QUADSIM_FUZZ)
  add_executable(fuzz_make_link_corpus make_link_corpus.cc)
  target_link_libraries(fuzz_make_link_corpus PRIVATE quadsim_mavlink quadsim_ardupilot quadsim_warnings)
endif()

if(QUADSIM_FUZZ)
  list(TRANSFORM QUADSIM_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE all)
  add_custom_target(fuzz_all DEPENDS ${all})
endif()
