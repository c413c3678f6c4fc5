# The real PX4 flies a 4 m square at 2.5 m, one corner every 8 s (MAV_CMD_DO_REPOSITION for
# each goto), comes back over its start and lands. Needs PX4 (QUADSIM_PX4_DIR).
name: px4_waypoint_square
description: "PX4 SITL: take off, fly a 4 m square by reposition commands, land"
duration_s: 80
vehicle: iris
seed: 13
physics: {rate_hz: 1000}
# GPS velocity noise as PX4's Gazebo GPS model makes it (see takeoff_hover_land.yaml).
sensors: {gps: {velocity_xy: {density_per_rthz: 0.02}, velocity_z: {density_per_rthz: 0.04}}}
controller: {type: px4, startup_timeout_s: 60, timeout_s: 2}
timeline:
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 2.5}}
  - {at_s: 24, goto: {position_m: [4, 0, 2.5]}}
  - {at_s: 32, goto: {position_m: [4, 4, 2.5]}}
  - {at_s: 40, goto: {position_m: [0, 4, 2.5]}}
  - {at_s: 48, goto: {position_m: [0, 0, 2.5]}}
  - {at_s: 58, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: final_position_error_m, window_s: [29, 31], below: 1.0}
  - {metric: final_position_error_m, window_s: [37, 39], below: 1.0}
  - {metric: final_position_error_m, window_s: [45, 47], below: 1.0}
  - {metric: final_position_error_m, window_s: [55, 57], below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
