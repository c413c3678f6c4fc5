# Motor 2 becomes 6 times slower (tau_scale 6): attitude tracking degrades, the hover holds.
name: motor_lag
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 2, kind: lag, tau_scale: 6}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 0.5}
