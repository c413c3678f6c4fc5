# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: controller: ArduPilot's servo frame rate 1200 Hz (controller.rate_hz = SITL's SIM_RATE_HZ) must divide the physics rate 1000 Hz: set physics: {rate_hz: 1200} and a sensors.imu.rate_hz that divides it (1200 Hz: a sample per frame)
vehicle: iris
duration_s: 1
controller: {type: ardupilot}
timeline:
  - {at_s: 0, arm: true}
