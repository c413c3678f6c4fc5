# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: physics.rate_hz: 333 Hz is not a multiple of the IMU rate 1000 Hz (sensors.imu.rate_hz): every sensor, controller, wind and metric rate must divide the physics rate
vehicle: iris
duration_s: 1
physics: {rate_hz: 333}
