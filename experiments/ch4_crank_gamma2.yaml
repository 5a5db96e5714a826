name: ch4_crank_gamma2
description: >
  Sec. 4.6, Fig. 4.9: the 3R-VSA (horizontal plane) turns a crank (4.16)-(4.18) with aspect ratio
  gamma = 2: the small compliance lambda2 / gamma is tangential (the lambda1 axis turns with the
  crank, angle pi/2 + 2 pi t), the large one, lambda2 = 0.1, radial (docs/errata.md §11).
robot:
  links: [0.46, 0.43, 0.11]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
task:
  space: particle_planar
  motion: {type: circle, center: [0.5, 0], radius: 0.2}
  compliance:
    type: eigen
    lambda2: 0.1
    aspect_ratio: 2
    angle: {linear: [pi/2, 5*pi/2]}
start:
  angles_deg: [42.26, -70.17, -72.79]
  compliances: [0.0572, 0.146, 7.36]
planner:
  criterion: actuator
deform:
  boundary: periodic
  nodes: 25
  arc_half_width: 0.5
