# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline[0].motors[2]: must be within [0, 1], got 1.5
vehicle: iris
duration_s: 1
controller: {type: open_loop}
timeline:
  - {at_s: 0.5, motors: [0.8, 0.8, 1.5, 0.8]}
