# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:10: timeline[0].sticks: ArduCopter takes no sticks from the timeline (it would need RC input): fly it with mode, takeoff, goto, hold and land
vehicle: iris
duration_s: 3
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot}
timeline:
  - {at_s: 0, sticks: {throttle_deg: 30}}
