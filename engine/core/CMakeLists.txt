# Errors, output files, math and frames (Euler angles, geodetic), random streams, tick periods.
quadsim_engine_library(quadsim_core
  SOURCES errors.cc format.cc geodetic.cc noise.cc output_file.cc
  PUBLIC Eigen3::Eigen)
