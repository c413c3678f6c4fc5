# Motor 1 (PX4 output 1, front right) stops in a hover at 2.5 m: a quad cannot fly on three
# rotors, and PX4 has no failure mode that would save it, so a crash is the right verdict.
# Needs PX4 (QUADSIM_PX4_DIR).
name: px4_motor_off_crash
description: "PX4 SITL: one motor off in hover: the quad comes down"
duration_s: 40
vehicle: iris
seed: 13
physics: {rate_hz: 1000}
# GPS velocity noise as PX4's Gazebo GPS model makes it (see takeoff_hover_land.yaml).
sensors: {gps: {velocity_xy: {density_per_rthz: 0.02}, velocity_z: {density_per_rthz: 0.04}}}
controller: {type: px4, startup_timeout_s: 60, timeout_s: 2}
timeline:
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 2.5}}
  - {at_s: 28, fault: {motor: 0, kind: "off"}}
expect:
  - {metric: crashed, equals: true}
  - {metric: time_to_ground_s, window_s: [28, 40], below: 3}
  - {metric: mean_omega0_radps, window_s: [28.5, 29.5], below: 150}   # the motor did stop
