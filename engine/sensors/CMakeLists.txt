# IMU, barometer, magnetometer and GPS models with their noise.
quadsim_engine_library(quadsim_sensors
  SOURCES barometer.cc gps.cc imu.cc magnetometer.cc sensor_context.cc sensors.cc
  PUBLIC quadsim_core)
