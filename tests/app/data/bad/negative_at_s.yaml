# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: timeline[0].at_s: must not be negative, got -1
vehicle: iris
duration_s: 1
timeline:
  - {at_s: -1, arm: true}
