# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:11: timeline[1]: controller type ardupilot takes only {at_s: 0, arm: true} (ArduPilot's own modes and arming are MAVLink commands, not timeline entries)
vehicle: iris
duration_s: 3
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 2}}
