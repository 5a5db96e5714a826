name: ch3_general
description: >
  Sec. 3.7.3, the general task (Figs. 3.14-3.15): the thesis only draws its cubic spline. This one
  keeps the property that matters (docs/errata.md §13): its distance from the base oscillates across
  d3 = 7/15 six times, starting and ending outside (W-sheet 4) and staying above d2 = 1/3, so it
  crosses 12 coregular values with the sub-task pattern S1, C2, C1, ..., C2, T1 and has
  2 * 3^6 * 5^5 = 4,556,250 homotopy classes by (3.4). Waypoints at 25 degree steps with radii
  alternating 0.6 and 0.38. Free ends, minimum actuator-velocity norm (3.15)-(3.16).
robot:
  links: [0.4, 1/3, 4/15]
  transmission_ratios: [1, 0.6, 4/15]
task:
  space: particle_planar
  motion:
    type: spline
    waypoints: [[0.6, 0.0], [0.3444, 0.1606], [0.3857, 0.4596], [0.0984, 0.3671], [-0.1042, 0.5909],
                [-0.2180, 0.3113], [-0.5196, 0.3000], [-0.3786, 0.0331], [-0.5638, -0.2052],
                [-0.2687, -0.2687], [-0.2052, -0.5638], [0.0331, -0.3786], [0.3000, -0.5196]]
start:
  angles: [0.0, 1.0, 1.0]
  projection_tolerance: 10
planner:
  criterion: actuator
bb:
  time_budget: 3600           # seconds; the result reports the gap to the classes left
dp:
  times: 201
  spacing: 0.02
