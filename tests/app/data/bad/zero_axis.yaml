# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: DIR/zero_axis.vehicle.yaml:11: rotors[2].axis_body: axis must not be zero
vehicle: zero_axis.vehicle.yaml
duration_s: 1
controller: {type: open_loop}
