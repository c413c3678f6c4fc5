# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: controller.channels: expected 4 servo channels (one per rotor of the vehicle), got 3
vehicle: iris
duration_s: 1
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, channels: [1, 2, 3]}
timeline:
  - {at_s: 0, arm: true}
