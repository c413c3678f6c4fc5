# Motor 3 wired backwards mid-flight: its propeller pushes down and the vehicle goes in.
name: motor_reversed
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 3, kind: reversed}}
expect:
  - {metric: crashed, equals: true}
  - {metric: time_to_ground_s, window_s: [15, 30], below: 5}
