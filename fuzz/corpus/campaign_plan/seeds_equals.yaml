name: seeds_equals
description: "two scenarios, a list axis of maps, seeds and an equals rule"
scenarios: [../hover_motor_loss.yaml, ../takeoff_hover_land.yaml]
matrix:
  - {key: "duration_s", values: [3, 4], label: duration}
  - {key: "world.wind", values: ["{speed_mps: 2}", "{}"], label: wind}
seeds: [1, 2]
metrics: [crashed, max_tilt_deg]
expect_verdict:
  - {when: {duration: {equals: 3}}, verdict: pass}
  - {when: {duration: {above: 3.5, below: 10}}, verdict: fail}
