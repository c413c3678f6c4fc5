# Rendering fixture (tests/render/render_scenario_test.cc, verbs_test.cc): the iris takes off
# to 1.6 m and flies east at up to 5 m/s into a 3 m high box standing 3.5 m east of its
# start, faster than its 3 m/s crash limit. The crash snapshot fires in the crash's tick,
# from a fixed camera south of the box that sees its west and south faces, the vehicle
# against the west face and the box's shadow east of it.
name: obstacle_crash
vehicle: iris
duration_s: 6
seed: 5
controller: {type: cascaded, estimator: truth}
world:
  obstacles: [{box_m: [1, 3, 3], position_m: [4, 0, 1.5], yaw_deg: 0}]
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 0.5, takeoff: {altitude_m: 1.6}}
  - {when: {altitude_above_m: 1.5}, goto: {position_m: [8, 0, 1.6], yaw_deg: 0, speed_mps: 5}}
  - {when: {after_event: crash}, snapshot: {camera: {type: fixed, position_m: [2.5, -6.5, 3], target_m: [3.8, 0, 1.2]},
                                            file: crash.png}}
expect:
  - {metric: crashed, equals: true}
