# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: expect[0].equals: crashed is true or false, got "5": expected equals: true or equals: false
vehicle: iris
duration_s: 1
expect:
  - {metric: crashed, equals: 5}
