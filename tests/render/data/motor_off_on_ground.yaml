# Rendering fixture (tests/render/render_scenario_test.cc): the iris on the ground with its
# motors at low throttle (far below hover), motor 2 (cw) switched off at 0.5 s while motor 3
# (the other cw one) goes to sqrt(2) x 0.1 so the reactive torques still cancel and the
# vehicle stays (nearly: it creeps ~0.02 mm) put on the ground; two snapshots from a camera fixed overhead, 0.31 s apart, when motor 2 has
# long stopped and the others spin.
name: motor_off_on_ground
vehicle: iris
duration_s: 1.6
seed: 3
controller: {type: open_loop}
world: {friction: 2.0}
timeline:
  - {at_s: 0, motors: [0.1, 0.1, 0.1, 0.1]}
  - {at_s: 0.5, fault: {motor: 2, kind: "off"}}
  - {at_s: 0.5, motors: [0.1, 0.1, 0.1, 0.141421]}
  - {at_s: 1.2, snapshot: {camera: {type: fixed, position_m: [0, -0.2, 2.5]}, file: a.png, overlay: false, trail: false}}
  - {at_s: 1.51, snapshot: {camera: {type: fixed, position_m: [0, -0.2, 2.5]}, file: b.png, overlay: false, trail: false}}
  - {when: {after_event: fault}, snapshot: {camera: chase, file: fault.png}}
