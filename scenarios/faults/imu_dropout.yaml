# The IMU stops delivering for 0.2 s: the estimator coasts, the vehicle recovers.
name: imu_dropout
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: imu, kind: dropout, duration_s: 0.2}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 1.0}
