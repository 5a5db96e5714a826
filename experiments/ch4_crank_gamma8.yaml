name: ch4_crank_gamma8
description: >
  The crank of ch4_crank_gamma2.yaml with aspect ratio gamma = 8 (not in the thesis): the task on
  which session 15's window bounds certified a wrong optimum (33.4144) and the sub-task bounds
  alone certify nothing; the solve certifies 32.634 on both elbows, below the DP baseline's 33.4133
  (docs/reproduction.md, Ch. 4, "Why the piece optima missed").
robot:
  links: [0.46, 0.43, 0.11]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
task:
  space: particle_planar
  motion: {type: circle, center: [0.5, 0], radius: 0.2}
  compliance:
    type: eigen
    lambda2: 0.1
    aspect_ratio: 8
    angle: {linear: [pi/2, 5*pi/2]}
planner:
  criterion: actuator
deform:
  boundary: periodic
  nodes: 25
  arc_half_width: 0.5
