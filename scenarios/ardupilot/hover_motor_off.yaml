# The real ArduPilot SITL loses motor 0 (front right, M1) entirely in a 5 m hover. A quad
# cannot hold attitude on three rotors: it spins and falls, and a crash is the right verdict.
# Needs arducopter (QUADSIM_ARDUPILOT_DIR).
name: ardupilot_hover_motor_off
description: "ArduPilot SITL: motor M1 off in a 5 m hover: the quad crashes"
vehicle: iris
duration_s: 80
seed: 13
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}
controller: {type: ardupilot, speedup: 10, startup_timeout_s: 30, timeout_s: 1}
timeline:
  - {at_s: 0, mode: GUIDED}
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 5}}
  - {when: {altitude_above_m: 4.5, delay_s: 5}, fault: {motor: 0, kind: "off"}}
expect:
  - {metric: crashed, equals: true}
  - {metric: max_altitude_m, within: [4.5, 5.8]}
  - {metric: commands_refused, equals: 0}
