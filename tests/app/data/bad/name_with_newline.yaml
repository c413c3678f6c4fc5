# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: name: holds the control character 0x0a at offset 3: it must be a plain file name (it names the output folder)
name: "two\nlines"
vehicle: iris
duration_s: 1
