# White noise of sigma 0.1 on motor 0's throttle: the rotor's speed scatters, the vehicle
# holds position.
name: motor_noise
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 0, kind: noise, sigma: 0.1}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 0.5}
  - {metric: std_omega0_radps, window_s: [18, 30], above: 10}
