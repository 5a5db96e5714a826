name: ch3_task2
description: >
  Sec. 3.7.2, Task 2 (Fig. 3.12): crosses two coregular values, d2 = 1/3 and d3 = 7/15, with two
  self-motion manifolds (W-sheet 3) between them: from W-sheet 2 to W-sheet 4.
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion: {type: linear, start: [0.28, 0.0], end: [0.5, 0.3]}
start:
  angles: [1.5, -2.5, -1.0]
  projection_tolerance: 10
planner:
  criterion: actuator
bb:
  cull: false                 # deform every class: all locally optimal paths (Fig. 3.12)
  initial_paths_per_class: 4
