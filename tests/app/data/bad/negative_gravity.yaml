# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: world.gravity_mps2: must not be negative, got -9.8
vehicle: iris
duration_s: 1
world: {gravity_mps2: -9.8}
