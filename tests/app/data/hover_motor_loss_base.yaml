# Base case of scenarios/campaigns/motor_loss_sweep.yaml (kept out of scenarios/, where every
# file must pass on its own): iris hovering at 10 m loses effectiveness on one motor at 8 s.
# Survivable = no crash and the position held within 1 m for the 12 s after the fault.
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
