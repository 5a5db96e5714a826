name: ch3_four_crossings
description: >
  The first 100 degrees of the 12-crossing task (experiments/ch3_general.yaml): five of its
  waypoints, radii 0.6, 0.38, 0.6, 0.38, 0.6, so the distance from the base crosses d3 = 7/15 four
  times, sub-tasks S1, C2, C1, C2, T1 and 2 * 3^2 * 5 = 90 homotopy classes by (3.4). Small enough
  for a test of what the window bounds cull (tests/bb/test_bb_solver.cpp). Free ends, minimum
  actuator-velocity norm.
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion:
    type: spline
    waypoints: [[0.6, 0.0], [0.3444, 0.1606], [0.3857, 0.4596], [0.0984, 0.3671], [-0.1042, 0.5909]]
start:
  angles: [0.0, 1.0, 1.0]
  projection_tolerance: 10
planner:
  criterion: actuator
