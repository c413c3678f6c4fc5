# The real ArduPilot SITL flies a 10 m square at 5 m in GUIDED: each corner is a
# MAV_CMD_DO_REPOSITION (COMMAND_INT, latitude/longitude from quadsim's home, altitude above
# home), 10 s apart from 5 s after the climb passed 4.5 m, then LAND where it ended. quadsim's
# x is east, y north. Needs arducopter (QUADSIM_ARDUPILOT_DIR).
name: ardupilot_waypoint_square
description: "ArduPilot SITL: a 10 m square of repositions at 5 m, then LAND"
vehicle: iris
duration_s: 130
seed: 13
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, speedup: 10, startup_timeout_s: 30, timeout_s: 1}
timeline:
  - {at_s: 0, mode: GUIDED}
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 5}}
  - {when: {altitude_above_m: 4.5, delay_s: 5}, goto: {position_m: [10, 0, 5]}}
  - {when: {altitude_above_m: 4.5, delay_s: 15}, goto: {position_m: [10, 10, 5]}}
  - {when: {altitude_above_m: 4.5, delay_s: 25}, goto: {position_m: [0, 10, 5]}}
  - {when: {altitude_above_m: 4.5, delay_s: 35}, goto: {position_m: [0, 0, 5]}}
  - {when: {altitude_above_m: 4.5, delay_s: 45}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: final_altitude_m, below: 0.2}
  - {metric: final_position_error_m, below: 0.5}
