# The barometer drifts by 0.1 m/s from 28 s during a hover (1.7 m by the landing): PX4's
# EKF2 weighs it against GPS height and holds the true height within a metre, then lands.
# Needs PX4 (QUADSIM_PX4_DIR).
name: px4_baro_drift
description: "PX4 SITL: barometer drift of 0.1 m/s in hover"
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
  - {at_s: 28, fault: {sensor: baro, kind: drift, rate: 0.1}}
  - {at_s: 45, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_position_error_m, window_s: [28, 44], below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
