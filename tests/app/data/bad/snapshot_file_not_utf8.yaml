# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: timeline[0].snapshot.file: is not valid UTF-8 (byte 0xe9 at offset 3): quadsim's files and outputs are UTF-8 text
vehicle: iris
duration_s: 1
timeline:
  - {at_s: 0.5, snapshot: {file: "café.png"}}
