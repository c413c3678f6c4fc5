# Each of the iris's 4 motors losing effectiveness 1.0 ... 0.0 in 0.1 steps, in hover at
# 10 m (44 cases x 20 s): where does a channel stop being survivable? Down to 0.5 the
# controller holds position (spinning in yaw at 0.5); below 0.5 every channel crashes or
# loses the position, so those cases are expected to fail. A CI test (ctest campaign/...):
# it exits 1, naming the case, if the boundary moves either way.
# Run: quadsim campaign scenarios/campaigns/motor_loss_sweep.yaml
name: motor_loss_sweep
scenarios: [../hover_motor_loss.yaml]
matrix:
  - {key: "timeline[2].fault.motor", values: [0, 1, 2, 3], label: channel}
  - {key: "timeline[2].fault.effectiveness", range: {from: 1.0, to: 0.0, step: -0.1}, label: effectiveness}
metrics: [crashed, max_yaw_rate_dps, max_tilt_deg]
expect_verdict:
  - {when: {effectiveness: {below: 0.5}}, verdict: fail}
