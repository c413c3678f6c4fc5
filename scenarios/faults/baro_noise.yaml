# The barometer becomes 30 times noisier: the altitude estimate and so the vehicle wander more
# in height, the hover still holds.
name: baro_noise
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: baro, kind: noise, scale: 30}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_estimate_altitude_error_m, window_s: [15, 30], above: 0.4}   # healthy: 0.08
  - {metric: max_altitude_error_m, window_s: [15, 30], below: 1.5}
