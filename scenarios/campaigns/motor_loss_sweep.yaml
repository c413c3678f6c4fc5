# Each of the iris's 4 motors losing effectiveness 1.0 ... 0.0 in 0.1 steps, in hover at
# 10 m (44 cases x 20 s): where does a channel stop being survivable?
# Run: quadsim campaign scenarios/campaigns/motor_loss_sweep.yaml
name: motor_loss_sweep
scenarios: [../hover_motor_loss.yaml]
matrix:
  - {key: "timeline[2].fault.motor", values: [0, 1, 2, 3], label: channel}
  - {key: "timeline[2].fault.effectiveness", range: {from: 1.0, to: 0.0, step: -0.1}, label: effectiveness}
metrics: [crashed, max_yaw_rate_dps, max_tilt_deg]
