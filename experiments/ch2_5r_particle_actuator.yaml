name: ch2_5r_particle_actuator
description: >
  Sec. 2.6, Fig. 2.7: 5R-VSA in the horizontal plane, particle planar task (r = 5), minimum
  actuator-velocity norm. Task vectors as corrected in docs/errata.md §10; the printed start q0 is
  projected onto the task first.
robot:
  links: [0.4, 0.3, 0.15, 0.1, 0.05]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
task:
  space: particle_planar
  motion: {type: linear, start: [0.1, 0], end: [0.5, 0]}
  compliance: {type: linear, start: [0.1, 0.1], end: [0.05, 0.05]}   # diagonals
start:
  angles_deg: [62.7, -137, -46.0, -68.4, -82.7]
  compliances: [4.85, 0.654, 0.337, 3.76, 0.396]
planner:
  criterion: actuator
