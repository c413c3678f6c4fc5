# iris flies a 10 m square at 10 m altitude through four goto waypoints at 2 m/s, turning
# to face each leg, then returns home and lands.
name: waypoint_square
vehicle: iris
duration_s: 75
seed: 3
world: {wind: {mean_mps: [1, 0, 0]}}
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 8, goto: {position_m: [10, 0, 10], yaw_deg: 0, speed_mps: 2}}
  - {at_s: 16, goto: {position_m: [10, 10, 10], yaw_deg: 90, speed_mps: 2}}
  - {at_s: 24, goto: {position_m: [0, 10, 10], yaw_deg: 180, speed_mps: 2}}
  - {at_s: 32, goto: {position_m: [0, 0, 10], yaw_deg: -90, speed_mps: 2}}
  - {at_s: 42, goto: {position_m: [0, 0, 10], yaw_deg: 0, speed_mps: 2}}
  - {at_s: 50, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [8, 50], below: 1.0}
  - {metric: rms_position_error_m, window_s: [8, 50], below: 0.5}
  - {metric: final_position_error_m, window_s: [38, 42], below: 0.3}
  - {metric: landing_speed_mps, below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
