# Open-loop hop of the iris: equal throttle on all four motors, no controller. The iris
# is symmetric enough that it rises straight up, coasts, hovers and sinks back to the ground.
# Hover throttle: omega_hover / cr = 793.6 / 1100 = 0.7214.
name: open_loop_hop
description: "iris open-loop hop: climb, coast, hover, descend, touch down"
vehicle: iris
duration_s: 12
seed: 1
controller: {type: open_loop}
timeline:
  - {at_s: 0.5, motors: [0.78, 0.78, 0.78, 0.78]}
  - {at_s: 2.5, motors: [0.66, 0.66, 0.66, 0.66]}
  - {at_s: 4.5, motors: [0.7214, 0.7214, 0.7214, 0.7214]}
  - {at_s: 7.0, motors: [0.70, 0.70, 0.70, 0.70]}
  - {at_s: 11.0, motors: [0, 0, 0, 0]}
