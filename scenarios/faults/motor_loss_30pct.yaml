# iris loses 30 % effectiveness on motor 2 in hover at 10 m: it holds position within 0.5 m
# (PX4-style criterion); the controller's command to motor 2 rises to make up for it.
name: motor_loss_30pct
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 2, kind: loss, effectiveness: 0.7}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [15, 30], below: 0.5}
  - {metric: mean_cmd2, window_s: [18, 30], above: 0.78}     # healthy hover: 0.721
