name: ch3_task1_fixed
description: >
  Task 1 of Sec. 3.7.2 (experiments/ch3_task1.yaml: one coregular value, d3, sub-tasks S1 and T2)
  with fixed ends (3.2). The fixed start lies on one arc of its self-motion between the connection
  paths A and B, so the paths from it to the two bifurcation branches fall into the 5 classes of
  R^{C1} from that arc; the fixed end lies on one of the two manifolds of W-sheet 3, reached from
  its branch in 3 classes (R^{C2}): 9 classes where free ends have 2.
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion: {type: linear, start: [0.6, 0.2], end: [0.3, 0.25]}
start:
  angles: [0.9, -1.2, -1.5]
  projection_tolerance: 10
end:
  angles: [2.0, -1.0, -2.0]
  projection_tolerance: 10
planner:
  criterion: actuator
deform:
  boundary: fixed
