# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: YAML syntax error: end of sequence flow not found
vehicle: iris
duration_s: [1, 2
seed: 3
