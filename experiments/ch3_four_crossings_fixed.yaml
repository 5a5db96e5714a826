name: ch3_four_crossings_fixed
description: >
  The four-crossing task (experiments/ch3_four_crossings.yaml) with fixed ends (3.2): the start
  and end configurations are given (projected onto the task's end points). A fixed end is a point,
  so the paths from it to a bifurcation branch differ by their crossings of the singularity
  connection paths: the first and last sub-tasks are R^{C1} restricted to the arc of the fixed
  configuration, S1(q0) and T1(qf), and the classes are 1^T M_1 ... M_5 1 of the sub-task transfer
  matrices instead of (3.4). Minimum actuator-velocity norm.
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
end:
  angles: [1.2, 1.5, 1.5]
  projection_tolerance: 10
planner:
  criterion: actuator
deform:
  boundary: fixed
