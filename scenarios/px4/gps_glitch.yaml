# The GPS jumps 5 m east for 5 s during a hover: PX4's EKF2 rejects or follows part of the
# jump, the iris is pulled with it and comes back when the glitch ends, then lands.
# Needs PX4 (QUADSIM_PX4_DIR).
name: px4_gps_glitch
description: "PX4 SITL: a 5 m GPS glitch for 5 s in hover"
duration_s: 65
vehicle: iris
seed: 13
physics: {rate_hz: 1000}
# GPS velocity noise as PX4's Gazebo GPS model makes it (see takeoff_hover_land.yaml).
sensors: {gps: {velocity_xy: {density_per_rthz: 0.02}, velocity_z: {density_per_rthz: 0.04}}}
controller: {type: px4, startup_timeout_s: 60, timeout_s: 2}
timeline:
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 2.5}}
  - {at_s: 28, fault: {sensor: gps, kind: glitch, offset_m: [5, 0, 0], duration_s: 5}}
  - {at_s: 48, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_position_error_m, window_s: [28, 47], below: 6}
  - {metric: final_position_error_m, window_s: [44, 47], below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
