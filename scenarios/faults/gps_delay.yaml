# GPS samples arrive 0.4 s later than the 120 ms the estimator allows for: the position loop,
# fed stale fixes, goes unstable during a 5 m goto and does not settle (0.25 s more still
# flies: max error 0.59 m, as healthy). A limit of the estimator this case keeps in view.
name: gps_delay
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: gps, kind: delay, delay_s: 0.4}}
  - {at_s: 16, goto: {position_m: [5, 0, 10], speed_mps: 2}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_position_error_m, window_s: [16, 30], above: 3}   # healthy receiver: 0.6
