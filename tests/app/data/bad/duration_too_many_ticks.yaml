# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:5: duration_s: too long: 200000 s at 100000 Hz is more than the 1e10 physics ticks a run may have
vehicle: iris
duration_s: 2e5
physics: {rate_hz: 100000}
sensors: {imu: {rate_hz: 1000}}
