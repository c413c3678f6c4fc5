# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline[0].motors: expected 4 commands (one per rotor of iris), got 3
vehicle: iris
duration_s: 1
controller: {type: open_loop}
timeline:
  - {at_s: 0.5, motors: [0.7, 0.7, 0.7]}
