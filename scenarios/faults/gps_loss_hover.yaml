# GPS lost for 10 s in hover: altitude holds on the barometer; horizontal position drifts
# on the IMU alone and recovers when the fix returns.
name: gps_loss_hover
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {sensor: gps, kind: loss, duration_s: 10}}
expect:
  - {metric: crashed, equals: false}
  - {metric: max_altitude_error_m, window_s: [15, 25], below: 0.5}
  - {metric: final_position_error_m, window_s: [28, 30], below: 0.5}
