# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: controller: the default channels [1, 2, 3, 4] are for a quad; this vehicle has 6 rotors: give channels, one servo channel per rotor
vehicle: hexa
duration_s: 1
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot}
timeline:
  - {at_s: 0, arm: true}
