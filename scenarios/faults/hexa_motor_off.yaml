# The hexarotor loses motor 0 in hover and keeps flying on five: altitude within +-4 m
# (PX4 control-allocation test figure), then it lands.
name: hexa_motor_off
vehicle: hexa
duration_s: 60
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 0, kind: "off"}}
  - {at_s: 35, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_altitude_error_m, window_s: [15, 35], below: 4}
  - {metric: mean_omega0_radps, window_s: [16, 35], below: 5}
  - {metric: final_altitude_m, below: 0.2}
  - {metric: landing_speed_mps, below: 1.5}
