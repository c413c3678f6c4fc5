# Benchmark flight: iris held at 10 m by its exact open-loop hover command for 60 s.
# omega_hover = sqrt(m g / (4 kf)) = 793.5413 rad/s, sigma = omega_hover / cr = 0.72140120.
name: bench_iris_hover_open_loop
vehicle: iris
duration_s: 60
seed: 1
controller: {type: open_loop}
initial: {position_m: [0, 0, 10], motors_radps: [793.5413, 793.5413, 793.5413, 793.5413]}
timeline:
  - {at_s: 0, motors: [0.72140120, 0.72140120, 0.72140120, 0.72140120]}
