name: ch3_quarter_turn
description: >
  Sec. 3.6 check: the Ch. 3 arm's tip turns a quarter circle of radius 0.7 around the base, inside
  W-sheet 4 (one closed self-motion manifold). With fixed ends the deformed cost is checked against
  dynamic programming in tests/deform/test_reduced_deformation.cpp.
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion: {type: circle, center: [0, 0], radius: 0.7, turns: 0.25}
start:
  angles: [0.9, -1.2, -1.5]
  projection_tolerance: 10
planner:
  criterion: actuator
deform:
  boundary: fixed
