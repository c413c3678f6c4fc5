# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:9: timeline[0].mode: unknown PX4 mode "GUIDED" (known: MANUAL, ALTCTL, POSCTL, AUTO.READY, AUTO.TAKEOFF, AUTO.LOITER, AUTO.MISSION, AUTO.RTL, AUTO.LAND, AUTO.PRECLAND, ACRO, OFFBOARD, STABILIZED)
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
controller: {type: px4}
timeline:
  - {at_s: 0, mode: GUIDED}
