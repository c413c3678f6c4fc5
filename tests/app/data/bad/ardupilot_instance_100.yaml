# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: controller.instance: must be within [0, 99], got 100
vehicle: iris
duration_s: 1
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, instance: 100}
timeline:
  - {at_s: 0, arm: true}
