# Motor 1 cuts out for 0.1 s of every second (duty 0.9): each cut is a jolt the controller
# recovers from.
name: motor_intermittent
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 1, kind: intermittent, period_s: 1.0, duty: 0.9}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 1.0}
