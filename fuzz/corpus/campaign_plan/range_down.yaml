name: range_down
scenarios: [../hover_motor_loss.yaml]
matrix:
  - {key: "timeline[2].fault.effectiveness", range: {from: 1.0, to: 0.0, step: -0.25}, label: eff}
expect_verdict:
  - {when: {eff: {below: 0.5}}, verdict: fail}
