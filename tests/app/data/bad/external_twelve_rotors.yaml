# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: vehicle: dodecarotor has 12 rotors; the HIL protocols of controller type external carry at most 8
vehicle: dodecarotor.vehicle.yaml
duration_s: 1
controller: {type: external, link: {protocol: framed}}
