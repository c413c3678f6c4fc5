# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: DIR/long_name.vehicle.yaml:2: name: is 300 bytes long, more than the 255 a file name may have (it names the output folder)
vehicle: long_name.vehicle.yaml
duration_s: 1
