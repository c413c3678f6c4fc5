# The real ArduPilot copter SITL flies the iris in quadsim: quadsim is its JSON physics (UDP
# 9002 + 10 instance, lockstep on the servo frames) and its ground station (MAVLink on TCP
# 5760 + 10 instance). The timeline is what a pilot at a ground station would do: GUIDED,
# arm (sent again every second until SITL's pre-arm checks pass: its EKF3 uses GPS only
# ~40 s after boot), take off to 5 m as soon as SITL says it is armed, hold 15 s from the
# moment it passed 4.5 m, then mode LAND; ArduPilot lands and disarms itself. Needs arducopter:
# QUADSIM_ARDUPILOT_DIR (or controller.firmware); ctest runs it with label autopilot.
name: ardupilot_takeoff_hover_land
description: "ArduPilot SITL: GUIDED, arm when ready, take off to 5 m, hold 15 s, LAND"
vehicle: iris
duration_s: 110
seed: 13
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}   # a sample per servo frame
controller: {type: ardupilot, speedup: 10, startup_timeout_s: 30, timeout_s: 1}
timeline:
  - {at_s: 0, mode: GUIDED}
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 5}}
  - {when: {altitude_above_m: 4.5, delay_s: 15}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_altitude_m, within: [4.6, 5.6]}
  - {metric: final_altitude_m, below: 0.2}
  - {metric: final_speed_mps, below: 0.1}
  - {metric: link_timeouts, equals: 0}
