# Iris hovering at 10 m loses effectiveness on one motor at 8 s; survivable = no crash and
# the position held within 1 m for the 12 s after the fault. As shipped the motor keeps all of
# it (effectiveness 1.0), so the file passes on its own like every scenario here; it is the
# base case of campaigns/motor_loss_sweep.yaml, which sweeps timeline[2].fault.
name: hover_motor_loss
vehicle: iris
duration_s: 20
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 8, fault: {motor: 0, kind: loss, effectiveness: 1.0}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [8, 20], below: 1.0}
