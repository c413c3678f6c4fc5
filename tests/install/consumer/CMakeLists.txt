# A project outside quadsim's tree that uses the installed engine, as tests/install/install_test.sh
# builds it: cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=<install prefix>.
cmake_minimum_required(VERSION 3.25)
project(quadsim_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(quadsim 0.1 REQUIRED)
message(STATUS "quadsim package: ${quadsim_DIR}")
foreach(layer engine core config physics sensors estimation control sim)
  if(NOT TARGET quadsim::${layer})
    message(FATAL_ERROR "find_package(quadsim) gave no target quadsim::${layer}")
  endif()
endforeach()

add_executable(free_fall free_fall.cc)
target_link_libraries(free_fall PRIVATE quadsim::engine)
target_compile_options(free_fall PRIVATE -Wall -Wextra -Werror)
