# The controller interface, the commander (timeline commands to set points), the cascaded and PD controllers, the mixer, motor-failure detection.
quadsim_engine_library(quadsim_control
  SOURCES cascaded_controller.cc commander.cc mixer.cc motor_failure_detector.cc pd_controller.cc
  PUBLIC quadsim_estimation quadsim_physics quadsim_core)
