# The estimator and its filters (attitude, altitude, horizontal position).
quadsim_engine_library(quadsim_estimation
  SOURCES altitude_filter.cc attitude_filter.cc axis_kalman_filter.cc estimator.cc position_filter.cc
  PUBLIC quadsim_sensors quadsim_core)
