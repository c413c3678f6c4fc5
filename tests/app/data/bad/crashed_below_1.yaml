# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: expect[0].below: crashed is true or false: compare it with equals: true or equals: false
vehicle: iris
duration_s: 1
expect:
  - {metric: crashed, below: 1}
