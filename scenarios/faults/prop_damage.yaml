# A damaged propeller on motor 2: 10 % thrust lost and a 3 N once-per-revolution imbalance,
# which shows as IMU vibration in the log.
name: prop_damage
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 2, kind: prop_damage, thrust_scale: 0.9, imbalance_N: 3}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 0.5}
  - {metric: rms_accel_vibration_mps2, window_s: [18, 30], above: 1.0}   # healthy: 0.24
