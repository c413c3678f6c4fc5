# The Simulation: one world, its vehicles, the phases of a tick, observers and outputs.
quadsim_engine_library(quadsim_sim
  SOURCES flight_log.cc metrics.cc recorders.cc simulation.cc
  PUBLIC quadsim_control quadsim_estimation quadsim_sensors quadsim_physics quadsim_core)
