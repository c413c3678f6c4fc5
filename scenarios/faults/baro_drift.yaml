# The barometer drifts by 0.5 m/s of apparent altitude: the vehicle is flown away from its
# altitude set point by the drift.
name: baro_drift
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: baro, kind: drift, rate: 0.5}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_estimate_altitude_error_m, window_s: [15, 30], above: 1.0}
