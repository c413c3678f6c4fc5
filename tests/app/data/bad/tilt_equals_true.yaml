# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: expect[0].equals: max_tilt_deg is a number, got true
vehicle: iris
duration_s: 1
expect:
  - {metric: max_tilt_deg, equals: true}
