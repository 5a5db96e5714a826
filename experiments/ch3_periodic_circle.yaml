name: ch3_periodic_circle
description: >
  Periodic ends (3.3) on the Ch. 3 arm: the tip turns once around a circle of radius 0.12 about
  (0.5, 0), so the distance from the base runs from 0.38 to 0.62 and crosses d3 = 7/15 twice. The
  task is shifted to start on the first crossing: sub-tasks C1 (outside d3) and C2 (inside), and the
  homotopy classes are the closed routes, from a branch back to the same branch: the trace of the
  product of the sub-task transfer matrices, tr([[3, 2], [2, 3]] [[3, 0], [0, 3]]) = 18. Minimum
  actuator-velocity norm.
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion: {type: circle, center: [0.5, 0.0], radius: 0.12}
planner:
  criterion: actuator
deform:
  boundary: periodic
