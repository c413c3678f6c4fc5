# GPS jumps 10 m east for 10 s: the estimate follows part of the jump, the vehicle is pulled
# with it (it trusts GPS), within ArduPilot's glitch-test bound of 20 m, and comes back.
name: gps_glitch_10m
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: gps, kind: glitch, offset_m: [10, 0, 0], duration_s: 10}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_estimate_position_error_m, window_s: [15, 25], above: 1.0}
  - {metric: max_position_error_m, window_s: [15, 30], below: 20}
  - {metric: final_position_error_m, window_s: [28, 30], below: 1.0}   # back once the glitch ends
