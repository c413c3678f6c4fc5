# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline: controller type ardupilot needs {at_s: 0, arm: true}: it hands the motors to ArduPilot, whose servo frames then drive every physics frame
vehicle: iris
duration_s: 1
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot}
