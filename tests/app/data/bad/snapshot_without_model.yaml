# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline[0].snapshot: vehicle no_model has no model to draw: add model: {file: ...} to DIR/no_model.vehicle.yaml
vehicle: no_model.vehicle.yaml
duration_s: 1
controller: {type: open_loop}
timeline:
  - {at_s: 0.5, snapshot: {file: hop.png}}
