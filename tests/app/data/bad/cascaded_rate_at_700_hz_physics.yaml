# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: physics.rate_hz: 700 Hz is not a multiple of the cascaded controller's rate 500 Hz: every sensor, controller, wind and metric rate must divide the physics rate
vehicle: iris
duration_s: 1
physics: {rate_hz: 700}
sensors: {imu: {rate_hz: 700}}
