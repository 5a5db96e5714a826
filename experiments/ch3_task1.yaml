name: ch3_task1
description: >
  Sec. 3.7.2, Task 1 (Fig. 3.11): the Ch. 3 arm crosses one coregular value, |p| = d3 = 7/15, from
  W-sheet 4 (one self-motion manifold) into W-sheet 3 (two manifolds). Our own task with that
  structure (the thesis draws its tasks without coordinates).
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]     # rho_i = link length beyond joint i (3.15)
task:
  space: particle_planar
  motion: {type: linear, start: [0.6, 0.2], end: [0.3, 0.25]}
start:
  angles: [0.9, -1.2, -1.5]
  projection_tolerance: 10
planner:
  criterion: actuator
