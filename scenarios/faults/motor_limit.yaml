# Motor 3's top speed drops to 820 rad/s, just above hover (793.5): it hovers, but the rotor
# never exceeds the cap even while the others manoeuvre.
name: motor_limit
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 3, kind: limit, omega_max_radps: 820}}
  - {at_s: 18, goto: {position_m: [3, 0, 10], speed_mps: 1}}
expect:
  - {metric: crashed, equals: false}
  - {metric: final_position_error_m, window_s: [28, 30], below: 1.0}
