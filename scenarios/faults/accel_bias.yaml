# A 0.3 m/s^2 bias on the x accelerometer: the estimator reads it as tilt, the vehicle
# flies tilted by about atan(0.3 / g) = 1.75 deg while holding position on GPS.
name: accel_bias
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: imu.accel.x, kind: bias, value: 0.3}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_estimate_attitude_error_deg, window_s: [20, 30], above: 1.0}
  - {metric: max_position_error_m, window_s: [15, 30], below: 1.0}
