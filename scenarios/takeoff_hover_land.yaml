# The published FlightGear + JSBSim HIL rig's experiment, on its quadrotor: take off to
# 10 m, hover 100 s in light Dryden turbulence with sensor noise on, flying on the
# estimator (not the truth), then land. The rig published RMS roll 0.8 deg, pitch 0.7 deg,
# yaw 1.2 deg and position hold 0.3 m for the hover, within +-0.5 m under disturbances.
name: takeoff_hover_land
description: "FlightGear HIL experiment: take off to 10 m, 100 s hover in light turbulence, land"
vehicle: fg_quad
duration_s: 140
seed: 42
world: {wind: {turbulence: light}}
controller: {type: cascaded, estimator: complementary}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {when: {altitude_above_m: 1.5}, snapshot: {camera: chase, file: takeoff.png}}
  - {at_s: 60, snapshot: {camera: {type: chase, fov_deg: 70, position_m: [-1.6, 0, 1.7]}, file: hover.png, size: [800, 600]}}
  - {at_s: 110, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_roll_error_deg, window_s: [10, 110], below: 0.8}
  - {metric: rms_pitch_error_deg, window_s: [10, 110], below: 0.7}
  - {metric: rms_yaw_error_deg, window_s: [10, 110], below: 1.2}
  - {metric: rms_position_error_m, window_s: [10, 110], below: 0.3}
  - {metric: max_position_error_m, window_s: [10, 110], below: 0.5}
  - {metric: overshoot_pct, window_s: [1, 10], below: 10}
  - {metric: landing_speed_mps, below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
