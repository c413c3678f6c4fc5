# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: controller.rate_hz: PX4's HIL_SENSOR rate 250 Hz is above the IMU rate 200 Hz (sensors.imu.rate_hz): PX4 would get the same sample twice
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
sensors: {imu: {rate_hz: 200}}
controller: {type: px4, rate_hz: 250}
timeline:
  - {at_s: 0, arm: true}
