# 3DR Iris as modelled by PX4's Gazebo classic SITL
# (PX4-SITL_gazebo-classic, models/iris/iris.sdf.jinja).
# Every number below is from that model unless marked "assumed".
name: iris
description: "3DR Iris quadrotor with the parameters of PX4's Gazebo simulation model (drag and crash limits assumed)"
source: "PX4-SITL_gazebo-classic models/iris/iris.sdf.jinja (base link mass and inertia, rotor poses, motor constants)"
mass_kg: 1.5                      # base link; Gazebo adds 0.045 kg of sensor/rotor links, left out
inertia_kgm2: {xx: 0.029125, yy: 0.029125, zz: 0.055225}
collision: {box_m: [0.47, 0.47, 0.11]}
drag_linear_Nspm: [0.1, 0.1, 0.1]   # assumed: Gazebo models rotor drag instead (rotorDragCoefficient 1.75e-4)
crash: {impact_speed_mps: 3.0, tilt_deg: 80}   # assumed limits
motor:
  thrust_model: quadratic
  kf_Ns2: 5.84e-6                 # motorConstant
  km_Nms2: 3.504e-7               # momentConstant 0.06 m x motorConstant
  tau_up_s: 0.0125                # timeConstantUp
  tau_down_s: 0.025               # timeConstantDown
  omega_min_radps: 0
  omega_max_radps: 1100           # maxRotVelocity
  command: {cr_radps: 1100, omega_b_radps: 0}
  rotor_inertia_kgm2: 2.74e-5     # rotor link Izz 2.74004e-4 spun at omega/10 in Gazebo
rotors:                           # PX4 quad-x channel order
  - {position_m: [0.13, -0.22, 0.023], spin: ccw}   # 0 front right
  - {position_m: [-0.13, 0.20, 0.023], spin: ccw}   # 1 back left
  - {position_m: [0.13, 0.22, 0.023], spin: cw}     # 2 front left
  - {position_m: [-0.13, -0.20, 0.023], spin: cw}   # 3 back right
# Check value: hover omega = sqrt(1.5 * 9.80665 / (4 * 5.84e-6)) = 793.54 rad/s.
model: {file: quadrotor.ac, scale: 1.0}   # assets/README.md: metres, body FLU, origin at the CoM
