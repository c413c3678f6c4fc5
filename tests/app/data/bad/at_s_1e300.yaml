# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: timeline[0].at_s: must be at most 1e7 s (115 days), got 1e300
vehicle: iris
duration_s: 1
timeline:
  - {at_s: 1e300, arm: true}
