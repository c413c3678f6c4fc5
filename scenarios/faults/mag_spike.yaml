# A 1 gauss spike on the magnetometer's x axis once a second: each one kicks the heading
# estimate, the yaw error grows.
name: mag_spike
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: mag.x, kind: spike, magnitude: 1.0, period_s: 1.0}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_yaw_error_deg, window_s: [16, 30], above: 0.3}   # healthy: 0.04
