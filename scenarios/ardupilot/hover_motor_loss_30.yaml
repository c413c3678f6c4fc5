# The real ArduPilot SITL loses 30 % of motor 0's thrust (front right, M1) in a 5 m hover:
# quadsim scales that rotor's thrust and torque to 0.7 from 5 s after the climb passed 4.5 m.
# ArduPilot's attitude loops answer with more output on that channel (cmd0 above the others
# in log.csv) and the vehicle holds and lands. Needs arducopter (QUADSIM_ARDUPILOT_DIR).
name: ardupilot_hover_motor_loss_30
description: "ArduPilot SITL: 30 % thrust loss on M1 in a 5 m hover, then LAND"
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
  - {when: {altitude_above_m: 4.5, delay_s: 5}, fault: {motor: 0, kind: loss, effectiveness: 0.7}}
  - {when: {altitude_above_m: 4.5, delay_s: 25}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_altitude_m, within: [4.6, 5.8]}
  - {metric: final_altitude_m, below: 0.2}
  - {metric: final_speed_mps, below: 0.1}
  # ArduPilot compensates (lockstep: the fault comes on at 54.4 s in every run): M1's output
  # rises to about 0.86 (0.72 / sqrt(0.7)) while the others stay at hover, about 0.72.
  - {metric: mean_cmd0, window_s: [60, 70], above: 0.8}
  - {metric: mean_cmd1, window_s: [60, 70], below: 0.76}
  - {metric: mean_cmd0, window_s: [45, 53], below: 0.76}
