# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: name: "flights/today" holds a '/': it must be a single file name (it names the output folder)
name: flights/today
vehicle: iris
duration_s: 1
