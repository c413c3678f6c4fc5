# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: controller.channels[3]: must be within [1, 16], got 17
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
controller: {type: px4, channels: [1, 2, 3, 17]}
timeline:
  - {at_s: 0, arm: true}
