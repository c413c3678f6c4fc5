# A 0.15 gauss field in body x (a power cable near the compass): the heading estimate and so
# the true yaw drift away from the set point.
name: mag_interference
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: mag, kind: interference, field_gauss: [0.15, 0, 0]}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_yaw_error_deg, window_s: [20, 30], above: 2}
