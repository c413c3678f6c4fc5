scenarios: [../faults/motor_lag.yaml]
matrix:
  - {key: "timeline[1].at_s", range: {from: 1, to: 1, step: 1}}
