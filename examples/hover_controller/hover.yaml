# The scenario examples/hover_controller flies with its own controller: the iris takes off to
# 3 m, moves 2 m east, hovers and lands, on the complementary estimator with sensor noise.
# quadsim run flies the same file with the built-in cascaded controller named below; the
# example ignores that key and flies ExampleController instead.
name: example_hover
description: "In-process C++ controller example: take off to 3 m, 2 m east, land"
vehicle: iris
duration_s: 30
seed: 3
controller: {type: cascaded, estimator: complementary}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 3}}
  - {at_s: 8, goto: {position_m: [2, 0, 3], yaw_deg: 0, speed_mps: 1}}
  - {at_s: 20, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_altitude_error_m, window_s: [6, 8], below: 0.2}
  - {metric: rms_position_error_m, window_s: [14, 20], below: 0.2}
  - {metric: rms_roll_error_deg, window_s: [3, 8], below: 1.5}
  - {metric: rms_pitch_error_deg, window_s: [3, 8], below: 1.5}
  - {metric: final_altitude_m, below: 0.2}
