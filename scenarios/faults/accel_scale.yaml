# The z accelerometer reads 10 % high: the altitude filter sees a climb that is not there
# until the barometer pulls it back.
name: accel_scale
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: imu.accel.z, kind: scale, factor: 1.1}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_estimate_altitude_error_m, window_s: [15, 30], above: 0.15}   # healthy: 0.08
  - {metric: max_altitude_error_m, window_s: [15, 30], below: 2.0}
