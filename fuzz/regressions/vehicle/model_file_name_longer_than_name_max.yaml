# Bitcraze Crazyflie 2.x, from the system identification of Förster (2015) as used by
# gym-pybullet-drones (assets/cf2x.urdf). Values not given there are marked "assumed".
name: crazyflie
description: "Bitcraze Crazyflie 2.x nano quadrotor, from Förster's 2015 system identification (motor lag and crash limits assumed)"
source: "Foerster 2015 Crazyflie 2.0 system identification, via gym-pybullet-drones assets/cf2x.urdf"
mass_kg: 0.027
inertia_kgm2: {xx: 1.4e-5, yy: 1.4e-5, zz: 2.17e-5}
collision: {cylinder: {radius_m: 0.06, length_m: 0.025}}
# The source models drag as 9.1785e-7 (xy) and 10.311e-7 (z) N s/m per rpm of all four
# rotors; times the hover total of 4 x 14468 rpm that is the linear body drag below.
drag_linear_Nspm: [0.0531, 0.0531, 0.0597]
crash: {impact_speed_mps: 2.0, tilt_deg: 80}     # assumed limits
motor:
  thrust_model: quadratic
  kf_Ns2: 2.882e-8                # 3.16e-10 N/rpm^2
  km_Nms2: 7.24e-10               # 7.94e-12 N m/rpm^2
  tau_up_s: 0.015                 # assumed
  tau_down_s: 0.015               # assumed
  omega_min_radps: 0
  omega_max_radps: 2273           # from thrust-to-weight 2.25: sqrt(2.25 m g / (4 kf))
  command: {cr_radps: 2273, omega_b_radps: 0}
  rotor_inertia_kgm2: 3.5e-8      # assumed: 0.2 g, 46 mm propeller
rotors:                           # X frame, arm 0.0397 m; channel order and spins as iris (assumed)
  - {position_m: [0.028072, -0.028072, 0], spin: ccw}   # 0 front right
  - {position_m: [-0.028072, 0.028072, 0], spin: ccw}   # 1 back left
  - {position_m: [0.028072, 0.028072, 0], spin: cw}     # 2 front left
  - {position_m: [-0.028072, -0.028072, 0], spin: cw}   # 3 back right
# Check value: hover omega = sqrt(0.027 * 9.80665 / (4 * 2.882e-8)) = 1515.5 rad/s (14,468 rpm).
model: {file: mmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmm.ac, scale: 1.0}   # assets/README.md: metres, body FLU, origin at the CoM
