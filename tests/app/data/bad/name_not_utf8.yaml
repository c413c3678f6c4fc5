# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: name: is not valid UTF-8 (byte 0xe9 at offset 3): quadsim's files and outputs are UTF-8 text
name: café
vehicle: iris
duration_s: 1
