# Open-loop hop of the iris: equal throttle on all four motors, no controller. The iris
# is symmetric enough that it rises straight up, coasts, hovers and sinks back to the ground.
# Hover throttle: omega_hover / cr = 793.6 / 1100 = 0.7214.
name: open_loop_hop
description: "iris open-loop hop: climb, coast, hover, descend, touch down"
vehicle: iris
duration_s: 12
seed: 1
controller: {type: open_loop}
timeline:
  - {at_s: 0.5, motors: [0.78, 0.78, 0.78, 0.78]}
  - {at_s: 2.5, motors: [0.66, 0.66, 0.66, 0.66]}
  - {at_s: 4.5, motors: [0.7214, 0.7214, 0.7214, 0.7214]}
  - {at_s: 7.0, motors: [0.70, 0.70, 0.70, 0.70]}
  - {at_s: 11.0, motors: [0, 0, 0, 0]}
# The expectations are the closed form of the vertical motion (vehicles/iris.yaml: m 1.5 kg,
# kf 5.84e-6, cr 1100, drag c 0.1 N s/m, tau up/down 12.5/25 ms; g 9.80665; CoM starts at
# the box's half height 0.055 m), not this run's output:
# - Each phase has constant thrust 4 kf (cr sigma)^2 (17.197, 12.312, 14.710, 13.850 N
#   against the weight 14.710 N), so m dv/dt = F - c v: v = v_inf + (v0 - v_inf) e^(-k t),
#   z = z0 + v_inf t + (v0 - v_inf)(1 - e^(-k t)) / k with k = c/m, v_inf = F / c.
# - The first-order motor makes each throttle step an impulse 4 kf (2 w1 D tau + D^2 tau / 2)
#   (D = w0 - w1, from integrating w(t)^2), less at 0.5 s what the ground holds until the
#   thrust reaches the weight (32 ms): -0.112, +0.117, -0.031, +0.021, +0.173 N s at 0.5,
#   2.5, 4.5, 7 and 11 s, each adding (P/m) e^(-k (t - t_j)) to v (the system is linear).
# Hence: apex 5.887 m at 4.33 s (6.005 m without the motor lag, 7.12 m without drag too);
# climb speed 3.039 m/s before the 2.5 s step and 3.117 m/s with all its impulse, so the
# peak lies between; fall from 11 s hits the ground at 11.063 s at 2.681 m/s (not a crash:
# the iris's limit is 3 m/s), then the vehicle rests on its box.
# Tolerances: 20 mm on the apex (the impulses take ~tau to arrive, P/m tau <= 3 mm each,
# and Bullet's 1 ms step); 5 ticks of contact detection on touchdown (5 ms, 5 g dt).
expect:
  - {metric: crashed, equals: false}
  - {metric: max_altitude_m, within: [5.867, 5.907]}
  - {metric: max_speed_mps, window_s: [0, 7], within: [3.03, 3.12]}
  - {metric: time_to_ground_s, window_s: [11, 12], within: [0.058, 0.068]}
  - {metric: landing_speed_mps, within: [2.63, 2.73]}
  - {metric: final_altitude_m, within: [0.054, 0.056]}
  - {metric: final_speed_mps, below: 0.01}
