# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: controller.rate_hz: PX4's HIL_SENSOR rate 300 Hz (controller.rate_hz) must divide the physics rate 1000 Hz
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
controller: {type: px4, rate_hz: 300}
timeline:
  - {at_s: 0, arm: true}
