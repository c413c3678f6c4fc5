# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: DIR/slow_imu.vehicle.yaml:8: sensors.imu.rate_hz: rate 7 Hz must divide the physics rate 1000 Hz of FILE
vehicle: slow_imu.vehicle.yaml
duration_s: 1
controller: {type: open_loop}
