# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: log.rate_hz: rate 300 Hz must divide the physics rate 1000 Hz
vehicle: iris
duration_s: 1
log: {rate_hz: 300}
