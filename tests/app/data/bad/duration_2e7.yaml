# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:5: duration_s: must be at most 1e7 s (115 days), got 2e7
vehicle: iris
duration_s: 2e7
