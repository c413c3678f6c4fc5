# A vehicle with a rotor axis of zero length: quadsim check refuses it.
name: zero_axis
source: "quadsim test corpus: iris with rotor 2's axis zero"
mass_kg: 1.5
inertia_kgm2: {xx: 0.029125, yy: 0.029125, zz: 0.055225}
collision: {box_m: [0.47, 0.47, 0.11]}
motor: {thrust_model: quadratic, kf_Ns2: 5.84e-6, km_Nms2: 3.504e-7, omega_max_radps: 1100}
rotors:
  - {position_m: [0.13, -0.22, 0.023], spin: ccw}
  - {position_m: [-0.13, 0.20, 0.023], spin: ccw}
  - {position_m: [0.13, 0.22, 0.023], spin: cw, axis_body: [0, 0, 0]}
  - {position_m: [-0.13, -0.20, 0.023], spin: cw}
