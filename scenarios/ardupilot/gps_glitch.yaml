# The real ArduPilot SITL's GPS jumps 10 m north for 10 s in a 5 m hover. ArduPilot makes its
# own GPS from the state quadsim sends, so the glitch is its own SITL parameter, set over
# MAVLink from the timeline: SIM_GPS1_GLTCH_X is a latitude offset in degrees (9e-5 deg =
# 10 m). A healthy firmware stays in the air, and lands where it is told once the glitch is
# over. Needs arducopter (QUADSIM_ARDUPILOT_DIR).
name: ardupilot_gps_glitch
description: "ArduPilot SITL: a 10 m GPS glitch (SIM_GPS1_GLTCH_X) for 10 s in a 5 m hover, then LAND"
vehicle: iris
duration_s: 110
seed: 13
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, speedup: 10, startup_timeout_s: 30, timeout_s: 1}
timeline:
  - {at_s: 0, mode: GUIDED}
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 5}}
  - {when: {altitude_above_m: 4.5, delay_s: 5}, param: {SIM_GPS1_GLTCH_X: 0.00009}}
  - {when: {altitude_above_m: 4.5, delay_s: 15}, param: {SIM_GPS1_GLTCH_X: 0}}
  - {when: {altitude_above_m: 4.5, delay_s: 30}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: final_altitude_m, below: 0.2}
  # The glitch comes at 54.4 s (lockstep: in every run). EKF3 rejects it ("GPS Glitch or
  # Compass error", a lane switch): the true position stays within centimetres of the hold.
  - {metric: max_position_error_m, window_s: [54, 79], below: 0.5}
