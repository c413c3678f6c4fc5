# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: initial.position_m: puts the vehicle 0.055000 m into the ground (its collision shape must stay above z = 0)
vehicle: iris
duration_s: 1
initial: {position_m: [0, 0, 0]}
