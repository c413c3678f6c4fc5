# The real ArduPilot SITL's barometer drifts at 0.1 m/s for 20 s (2 m) in a 5 m hover:
# ArduPilot makes its own barometer from the state, so the drift is its SITL parameter
# SIM_BARO_DRIFT (m/s), set over MAVLink from the timeline. A healthy firmware stays in the
# air, follows the barometer down part of the way, and lands. Needs arducopter (QUADSIM_ARDUPILOT_DIR).
name: ardupilot_baro_drift
description: "ArduPilot SITL: barometer drift 0.1 m/s (SIM_BARO_DRIFT) for 20 s in a 5 m hover, then LAND"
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
  - {when: {altitude_above_m: 4.5, delay_s: 5}, param: {SIM_BARO_DRIFT: 0.1}}
  - {when: {altitude_above_m: 4.5, delay_s: 25}, param: {SIM_BARO_DRIFT: 0}}
  - {when: {altitude_above_m: 4.5, delay_s: 30}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: final_altitude_m, below: 0.2}
  # The drift from 54.4 s to 74.4 s (lockstep: in every run): the barometer reads 2 m high by
  # the end and ArduPilot, which holds altitude on it with GPS, comes down about 1.4 m.
  - {metric: final_altitude_m, window_s: [73, 74], within: [3.2, 4.3]}
