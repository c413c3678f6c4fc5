# Motor 3 (PX4 output 3, front left) loses 30 % of its thrust during a hover at 2.5 m: PX4's
# allocation raises that output to hold attitude and height, and the iris lands as usual.
# Needs PX4 (QUADSIM_PX4_DIR).
name: px4_motor_loss_30pct
description: "PX4 SITL: 30 % thrust loss on one motor in hover, PX4 compensates"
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
  - {at_s: 28, fault: {motor: 2, kind: loss, effectiveness: 0.7}}
  - {at_s: 45, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_position_error_m, window_s: [30, 44], below: 1.0}
  - {metric: mean_cmd2, window_s: [31, 44], above: 0.8}     # healthy hover: about 0.72
  - {metric: final_altitude_m, below: 0.2}
