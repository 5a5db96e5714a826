name: ch3_task3
description: >
  Sec. 3.7.2, Task 3 (Fig. 3.13): both task ends lie on the coregular value |p| = d3 = 7/15; every
  point in between lies inside W-sheet 4 (one self-motion manifold).
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion:
    type: spline
    waypoints: [[7/15, 0], [0.55, 0.55], [0, 7/15]]
start:
  angles: [0.3, 0.5, 2.0]
  projection_tolerance: 10
planner:
  criterion: actuator
