# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: vehicle: unknown vehicle "iriss" (known: ...
vehicle: iriss
duration_s: 1
