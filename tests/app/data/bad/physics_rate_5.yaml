# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: physics.rate_hz: must be within [10, 100000], got 5
vehicle: iris
duration_s: 1
physics: {rate_hz: 5}
