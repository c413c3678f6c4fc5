# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:11: timeline[1].fault.sensor: ArduPilot SITL makes its own gps from the state quadsim sends, so this fault would not reach it (only imu faults do): set ArduPilot's SIM_GPS1_* (SIM_GPS1_ENABLE, SIM_GPS1_GLTCH_X/Y/Z, SIM_GPS1_NOISE, SIM_GPS1_JAM) in controller.params, or in a timeline entry {at_s: T, param: {NAME: value}}
vehicle: iris
duration_s: 3
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot}
timeline:
  - {at_s: 0, mode: GUIDED}
  - {at_s: 1, fault: {sensor: gps, kind: dropout}}
