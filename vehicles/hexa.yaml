# A hexarotor in X layout built from the iris motor and propeller (PX4-SITL_gazebo-classic
# iris: motorConstant, momentConstant, time constants, maxRotVelocity). It exists to show
# that a six-rotor frame flies with no new code: the mixer comes from the rotor geometry.
# Assumed (no published airframe): mass, inertia, arm length 0.275 m, collision box.
name: hexa
description: "Hexarotor made up for quadsim from the iris motors and propellers (frame, mass and inertia assumed)"
source: "iris motor/propeller from PX4 iris Gazebo model; frame, mass and inertia assumed"
mass_kg: 2.0                                       # assumed
inertia_kgm2: {xx: 0.045, yy: 0.045, zz: 0.085}   # assumed
collision: {box_m: [0.6, 0.6, 0.12]}              # assumed
drag_linear_Nspm: [0.12, 0.12, 0.12]              # assumed
crash: {impact_speed_mps: 3.0, tilt_deg: 80}      # assumed
motor:
  thrust_model: quadratic
  kf_Ns2: 5.84e-6
  km_Nms2: 3.504e-7
  tau_up_s: 0.0125
  tau_down_s: 0.025
  omega_min_radps: 0
  omega_max_radps: 1100
  command: {cr_radps: 1100, omega_b_radps: 0}
  rotor_inertia_kgm2: 2.74e-5
rotors:                     # arm 0.275 m every 60 deg from the front, alternating spin
  - {position_m: [0.2382, -0.1375, 0.02], spin: ccw}   # 0 at -30 deg (front right)
  - {position_m: [0.2382, 0.1375, 0.02], spin: cw}     # 1 at +30 deg (front left)
  - {position_m: [0, 0.275, 0.02], spin: ccw}          # 2 at +90 deg (left)
  - {position_m: [-0.2382, 0.1375, 0.02], spin: cw}    # 3 at +150 deg (back left)
  - {position_m: [-0.2382, -0.1375, 0.02], spin: ccw}  # 4 at -150 deg (back right)
  - {position_m: [0, -0.275, 0.02], spin: cw}          # 5 at -90 deg (right)
# Check value: hover omega = sqrt(2.0 * 9.80665 / (6 * 5.84e-6)) = 748.2 rad/s.
model: {file: hexarotor.ac, scale: 1.0}   # assets/README.md: metres, body FLU, origin at the CoM
