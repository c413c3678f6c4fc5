# Motor 1 sticks at its hover throttle; the vehicle still flies a 5 m goto on the other three,
# less precisely: the stuck rotor's speed no longer varies.
name: motor_stuck_goto
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 1, kind: stuck}}
  - {at_s: 18, goto: {position_m: [5, 0, 10], speed_mps: 1}}
expect:
  - {metric: crashed, equals: false}
  - {metric: std_omega1_radps, window_s: [16, 30], below: 2}
  - {metric: final_position_error_m, window_s: [28, 30], below: 1.0}
