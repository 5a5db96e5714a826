name: ch2_3r_vsa_pull
description: >
  Sec. 2.5, Fig. 2.6: 3R-VSA with gravity compensation slides a block to a wall (2.37)-(2.40),
  minimum actuator-velocity norm, started at the thesis's q0b (psi0 = pi, the "pull" path).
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
  angles_deg: [77.3, -121, -136]
  compliances: [0.111, 0.0840, 7.16]
planner:
  criterion: actuator
