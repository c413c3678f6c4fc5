# The quadrotor of the Diponegoro pilot-in-the-loop simulator and xPC Target real-time
# simulator, both published. Published: mass, inertia, arm, + frame with motors front,
# right, rear, left; front and rear clockwise, right and left counter-clockwise; the linear
# thrust model F_i = a v_i + b, M_i = c v_i + d of the pilot-in-the-loop paper, and the
# input map
#   U2 = l (F4 - F2), U3 = l (F3 - F1), U4 = M1 + M3 - M2 - M4,
# which body FLU reproduces with the channel order below. The coefficients a..d, the motor
# time constant, the rotor inertia J_TP and the collision box are not published: assumed
# (marked) for a thrust-to-weight ratio of 2 and a torque/thrust ratio of 0.016 m.
name: dipo_quad
description: "Quadrotor of the published Diponegoro pilot-in-the-loop and xPC simulators (thrust coefficients assumed)"
source: "the published Diponegoro pilot-in-the-loop simulator (mass, inertia, arm, linear thrust model, input map) and xPC Target real-time simulator (no drag modelled) (as transcribed in the project's reference notes, vehicles.md)"
mass_kg: 1.8
inertia_kgm2: {xx: 0.0397, yy: 0.0397, zz: 0.0594}
collision: {box_m: [0.6, 0.6, 0.12]}          # assumed
drag_linear_Nspm: [0, 0, 0]                   # the rigs model no drag (the xPC paper)
crash: {impact_speed_mps: 3.0, tilt_deg: 80}  # assumed
motor:
  thrust_model: linear
  a_N: 8.826                      # assumed: 2 x weight / 4 at full duty
  b_N: 0                          # assumed
  c_Nm: 0.1412                    # assumed: 0.016 m x a
  d_Nm: 0                         # assumed
  tau_up_s: 0.03                  # assumed
  tau_down_s: 0.03                # assumed
  omega_min_radps: 0
  omega_max_radps: 900            # assumed; with the linear model omega drives only lag and gyroscopics
  command: {cr_radps: 900, omega_b_radps: 0}
  rotor_inertia_kgm2: 3.0e-5      # assumed (J_TP not published)
rotors:
  - {position_m: [0.285, 0, 0], spin: cw}     # 0 = motor 1, front
  - {position_m: [0, -0.285, 0], spin: ccw}   # 1 = motor 2, right
  - {position_m: [-0.285, 0, 0], spin: cw}    # 2 = motor 3, rear
  - {position_m: [0, 0.285, 0], spin: ccw}    # 3 = motor 4, left
# Check value: hover duty = 1.8 * 9.80665 / (4 * 8.826) = 0.5 per motor.
model: {file: dipo_quad.ac, scale: 1.0}   # assets/README.md: metres, body FLU, origin at the CoM
