# The published Diponegoro pilot-in-the-loop simulator's stick test, on dipo_quad with its
# decentralized PD controller: the throttle stick at 27 deg holds the vehicle at 2 m; roll
# and pitch sticks of 32.5 deg (half of +-65 deg) command 10 deg of attitude. The stick
# mapping is quadsim's model of the rig: +-65 deg -> +-20 deg, throttle 27 deg -> 2 m.
name: dipo_pilot_sticks
vehicle: dipo_quad
duration_s: 40
seed: 11
controller: {type: pd}
timeline:
  - {at_s: 1, sticks: {throttle_deg: 27}}
  - {at_s: 15, sticks: {throttle_deg: 27, roll_deg: 32.5}}
  - {at_s: 16, sticks: {throttle_deg: 27, roll_deg: -32.5}}
  - {at_s: 17, sticks: {throttle_deg: 27}}
  - {at_s: 25, sticks: {throttle_deg: 27, pitch_deg: 32.5}}
  - {at_s: 26, sticks: {throttle_deg: 27, pitch_deg: -32.5}}
  - {at_s: 27, sticks: {throttle_deg: 27}}
  - {at_s: 33, sticks: {throttle_deg: 0}}
expect:
  - {metric: crashed, equals: false}
  - {metric: final_altitude_m, window_s: [10, 15], within: [1.9, 2.1]}
  - {metric: max_altitude_error_m, window_s: [10, 15], below: 0.1}
  - {metric: max_tilt_deg, window_s: [14, 18], within: [8, 14]}
  # The published gains are overdamped (zeta = 2.177 / (2 sqrt(12 x 0.0397)) = 1.58): a
  # +-10 deg doublet is tracked with about 5 deg RMS error over its 2 s.
  - {metric: rms_roll_error_deg, window_s: [15, 17], below: 6}
  - {metric: final_altitude_m, below: 0.2}
