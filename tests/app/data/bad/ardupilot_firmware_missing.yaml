# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: controller.firmware: "/nonexistent/arducopter" is not an executable file (the arducopter SITL binary)
vehicle: iris
duration_s: 1
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, firmware: /nonexistent/arducopter}
timeline:
  - {at_s: 0, arm: true}
