# The IMU stops delivering for 0.2 s: the estimator coasts, the vehicle recovers. The
# excursion depends on the noise at the moment of the dropout: 0.20-1.03 m over seeds 1-8
# (0.07-0.15 m without the fault).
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
  - {metric: max_position_error_m, window_s: [15, 30], below: 1.5}
  - {metric: max_position_error_m, window_s: [25, 30], below: 0.5}   # recovered: 0.11-0.30 m
