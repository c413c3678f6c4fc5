# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline[1].mode: mode LOITER: flight modes are an autopilot's (controller type ardupilot or px4); the built-in controllers have none (they fly takeoff, goto, hold and land as given)
vehicle: iris
duration_s: 3
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, mode: LOITER}
