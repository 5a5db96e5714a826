name: ch2_5r_general_joint
description: >
  Sec. 2.6, Figs. 2.9-2.10: 5R-VSA, general planar task (r = 1), minimum joint-velocity norm (W = I): joint 3's compliance saturates, is released, and the path terminates near a singularity.
robot:
  links: [0.4, 0.3, 0.15, 0.1, 0.05]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
task:
  space: general_planar
  motion: {type: linear, start: [0.1, 0, pi/2], end: [0.5, 0, pi/2]}
  compliance: {type: linear, start: [0.1, 0.1, 10], end: [0.05, 0.05, 10]}   # diagonals (x, y, rotation)
start:
  angles_deg: [62.7, -137, -46.0, -68.4, -82.7]
  compliances: [4.85, 0.654, 0.337, 3.76, 0.396]
planner:
  criterion: joint
