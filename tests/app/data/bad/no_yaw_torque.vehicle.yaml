# A vehicle the corpus scenarios fly: valid on its own (quadsim check says ok).
name: no_yaw_torque
source: "quadsim test corpus: iris with km_Nms2: 0 (no reactive torque, so no yaw control)"
mass_kg: 1.5
inertia_kgm2: {xx: 0.029125, yy: 0.029125, zz: 0.055225}
collision: {box_m: [0.47, 0.47, 0.11]}
motor: {thrust_model: quadratic, kf_Ns2: 5.84e-6, km_Nms2: 0, omega_max_radps: 1100}
rotors:
  - {position_m: [0.13, -0.22, 0.023], spin: ccw}
  - {position_m: [-0.13, 0.20, 0.023], spin: ccw}
  - {position_m: [0.13, 0.22, 0.023], spin: cw}
  - {position_m: [-0.13, -0.20, 0.023], spin: cw}
