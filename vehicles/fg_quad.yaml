# The quadrotor of a published FlightGear + JSBSim hardware-in-the-loop rig (the demo and
# the README's comparison table repeat its experiment). Published: mass, arm, inertia,
# linear drag, torque/thrust ratio and the + frame torque map
#   tau_phi = l (F2 - F4), tau_theta = l (F3 - F1), tau_psi = kappa (F1 - F2 + F3 - F4).
# Channels 0..3 are its motors 1..4: 1 front, 2 left, 3 rear, 4 right; 1 and 3 turn cw
# (their reactive torque is +z), 2 and 4 ccw. With body FLU this reproduces the map above.
# Not published: k_f, motor time constants, maximum speed, rotor inertia, collision box,
# crash limits; those are assumed (marked) for a thrust-to-weight ratio of 2.
name: fg_quad
description: "Quadrotor of a published FlightGear + JSBSim hardware-in-the-loop rig (motor constants assumed)"
source: "the published FlightGear + JSBSim hardware-in-the-loop quadrotor rig: mass, arm, inertia, drag, torque/thrust ratio and + frame torque map (as transcribed in the project's reference notes, vehicles.md)"
mass_kg: 1.2
inertia_kgm2: {xx: 0.05, yy: 0.05, zz: 0.1}
collision: {box_m: [0.5, 0.5, 0.1]}          # assumed
drag_linear_Nspm: [0.1, 0.1, 0.1]            # C_d = 0.1 N s/m
crash: {impact_speed_mps: 3.0, tilt_deg: 80} # assumed
motor:
  thrust_model: quadratic
  kf_Ns2: 5.884e-6                # assumed: 2 x weight / 4 at omega_max
  km_Nms2: 5.884e-8               # kappa = 0.01 m times kf
  tau_up_s: 0.02                  # assumed
  tau_down_s: 0.02                # assumed
  omega_min_radps: 0
  omega_max_radps: 1000           # assumed
  command: {cr_radps: 1000, omega_b_radps: 0}
  rotor_inertia_kgm2: 2.0e-5      # assumed
rotors:
  - {position_m: [0.25, 0, 0], spin: cw}     # 0 = motor 1, front
  - {position_m: [0, 0.25, 0], spin: ccw}    # 1 = motor 2, left
  - {position_m: [-0.25, 0, 0], spin: cw}    # 2 = motor 3, rear
  - {position_m: [0, -0.25, 0], spin: ccw}   # 3 = motor 4, right
# Check value: hover thrust per motor = 1.2 * 9.80665 / 4 = 2.942 N, omega = 707.1 rad/s.
model: {file: fg_quad.ac, scale: 1.0}   # assets/README.md: metres, body FLU, origin at the CoM
