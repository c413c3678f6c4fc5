# The barometer sticks at the start of the landing: the estimate stays near 10 m, so the
# controller drives the descent ever faster to make it move, and the vehicle hits the
# ground hard: quadsim detects the crash and reports the impact speed.
name: baro_stuck_landing
vehicle: iris
duration_s: 50
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, land: {}}
  - {at_s: 15, fault: {sensor: baro, kind: stuck}}
expect:
  - {metric: crashed, equals: true}
  - {metric: max_estimate_altitude_error_m, window_s: [15, 40], above: 1.0}
  - {metric: landing_speed_mps, above: 3}
