name: ch2_3r_vsa_push
description: >
  Sec. 2.5, Fig. 2.5: 3R-VSA with gravity compensation slides a block to a wall (2.37)-(2.40),
  minimum actuator-velocity norm, started at the thesis's q0a (psi0 = 0, the "push" path).
robot:
  links: [0.46, 0.43, 0.11]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
  gravity: {weights: [0.46, 0.43, 0.11]}
task:
  space: particle_planar
  motion: {type: linear, start: [0.3, 0.15], end: [0.7, 0.15]}
  compliance:
    type: eigen
    lambda2: 0.1
    aspect_ratio: {power: {offset: 11, scale: -1, base: 10}}   # gamma(t) = 11 - 10^t (2.40)
    angle: 0
start:
  angles_deg: [106, -149, 42.9]
  compliances: [0.187, 0.0676, 5.86]
planner:
  criterion: actuator
