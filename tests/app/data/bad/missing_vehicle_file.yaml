# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: vehicle: no vehicle file DIR/craft/none.yaml
vehicle: craft/none.yaml
duration_s: 1
