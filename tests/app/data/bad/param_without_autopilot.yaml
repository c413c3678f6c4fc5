# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: timeline[0].param: param sets an autopilot's parameters (controller type ardupilot or px4); the built-in controllers have none
vehicle: iris
duration_s: 3
timeline:
  - {at_s: 0, param: {SIM_GPS_DISABLE: 1}}
