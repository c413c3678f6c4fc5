# GPS samples arrive 0.4 s later than the receiver's 120 ms latency. The estimator replays a
# late fix exactly as long as it is younger than its 0.5 s history (0.25 s of extra delay
# still flies as healthy: max error 0.59 m); at 0.52 s old every fix is dropped, and the
# vehicle flies a 5 m goto on the IMU alone. The count of dropped fixes is deterministic;
# the drift it causes is not a stable figure (0.4 to 12 m over seeds 1-8), so it is not
# asserted. A limit of the estimator this case keeps in view.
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
  - {metric: gps_fixes_dropped, window_s: [0, 15], equals: 0}
  - {metric: gps_fixes_dropped, window_s: [16, 30], above: 60}   # 5 Hz for 14 s: 70
