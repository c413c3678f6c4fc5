# The published Diponegoro xPC Target real-time simulator: dipo_quad under the decentralized
# PD controller (vertical rate, roll, pitch, yaw; Ziegler-Nichols gains; 0.01 s sample time)
# holds 2 m; a pitch stick pulse accelerates it forward, and since the rig modelled no
# drag (dipo_quad has none) it keeps its velocity after the stick returns to centre.
name: dipo_xpc_pd
vehicle: dipo_quad
duration_s: 30
seed: 5
controller: {type: pd}
timeline:
  - {at_s: 1, sticks: {throttle_deg: 27}}
  - {at_s: 12, sticks: {throttle_deg: 27, pitch_deg: 16.25}}
  - {at_s: 14, sticks: {throttle_deg: 27}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_altitude_error_m, window_s: [8, 12], below: 0.1}
  # Sticks command attitude, not velocity: with no drag, small attitude-estimate errors let
  # it drift slowly before the pulse.
  - {metric: final_speed_mps, window_s: [8, 12], below: 0.5}
  - {metric: final_speed_mps, window_s: [20, 30], above: 1.0}
  - {metric: max_altitude_error_m, window_s: [15, 30], below: 0.2}
