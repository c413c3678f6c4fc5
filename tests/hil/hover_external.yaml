# A short flight for the HIL link tests: take off to 3 m, hover, land, with the controller
# on the other end of the link (the peer's port is set by the test with --set).
# Not under scenarios/: it needs quadsim-fc (or the test's own client) running.
name: hover_external
vehicle: fg_quad
duration_s: 20
seed: 3
controller: {type: external, estimator: complementary, link: {protocol: framed, peer: "127.0.0.1:9", startup_timeout_s: 20, timeout_s: 2}}
timeline:
  - {at_s: 0, arm: true}
  - {at_s: 1, takeoff: {altitude_m: 3}}
  - {at_s: 10, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: rms_position_error_m, window_s: [6, 10], below: 0.3}
  - {metric: landing_speed_mps, below: 1.0}
  - {metric: final_altitude_m, below: 0.2}
