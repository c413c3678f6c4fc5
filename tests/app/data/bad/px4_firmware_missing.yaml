# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: controller.firmware: "/nonexistent/px4-build" has no executable bin/px4 (expected a PX4 SITL build folder with bin/ and etc/)
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
controller: {type: px4, firmware: /nonexistent/px4-build}
timeline:
  - {at_s: 0, arm: true}
