# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: initial.motors_radps[1]: must be within [0, 1100], got 2000
vehicle: iris
duration_s: 1
initial: {motors_radps: [0, 2000, 0, 0]}
