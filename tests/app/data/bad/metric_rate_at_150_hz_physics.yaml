# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: physics.rate_hz: 150 Hz is not a multiple of the metric and wind rate 100 Hz: every sensor, controller, wind and metric rate must divide the physics rate
vehicle: iris
duration_s: 1
physics: {rate_hz: 150}
sensors: {imu: {rate_hz: 150}, baro: {rate_hz: 50}, mag: {rate_hz: 50}, gps: {rate_hz: 5, latency_s: 0.2}}
controller: {type: open_loop}
