# A 0.02 rad/s bias on the x gyro: the attitude filter's integrator takes it out slowly, and
# until it has the estimate carries an attitude error the vehicle flies with.
name: gyro_bias
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: imu.gyro.x, kind: bias, value: 0.02}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_estimate_attitude_error_deg, window_s: [15, 20], above: 1.0}   # the error it carries
  - {metric: max_position_error_m, window_s: [15, 30], below: 2.0}
