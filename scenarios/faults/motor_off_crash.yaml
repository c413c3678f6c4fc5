# iris with motor 0 off at 10 m cannot stay up: the crash is detected within PX4's terminate
# bound 2 + sqrt(2 h / g) = 3.43 s, with its impact speed and the yaw spin-up reported.
name: motor_off_crash
vehicle: iris
duration_s: 30
seed: 7
controller: {type: cascaded}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 10}}
  - {at_s: 15, fault: {motor: 0, kind: "off"}}
  - {when: {after_event: fault}, snapshot: {camera: chase, file: motor_off.png}}
  - {when: {after_event: crash}, snapshot: {camera: {type: chase, position_m: [-1.6, 0, 1.0]}, file: crash.png}}
expect:
  - {metric: crashed, equals: true}
  - {metric: time_to_ground_s, window_s: [15, 30], below: 3.43}
  - {metric: max_yaw_rate_dps, window_s: [15, 30], above: 90}
  - {metric: mean_omega0_radps, window_s: [15.5, 16.5], below: 150}   # the motor did stop
