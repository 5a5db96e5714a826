name: ch4_crank_gamma10
description: >
  Sec. 4.6, Fig. 4.11: the crank of ch4_crank_gamma2.yaml with aspect ratio gamma = 10 (the
  tangential compliance lambda2 / gamma = 0.01, the radial one lambda2 = 0.1). The start is the
  middle of the elbow-up start path on manifold 4 (bbplan manifolds: start_paths), the one the
  gamma = 2 start lies on.
robot:
  links: [0.46, 0.43, 0.11]
  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}
task:
  space: particle_planar
  motion: {type: circle, center: [0.5, 0], radius: 0.2}
  compliance:
    type: eigen
    lambda2: 0.1
    aspect_ratio: 10
    angle: {linear: [pi/2, 5*pi/2]}
start:
  angles_deg: [44.199, -73.552, -63.032]
  compliances: [0.01059, 0.03387, 7.99045]
planner:
  criterion: actuator
deform:
  boundary: periodic
  nodes: 25
  arc_half_width: 0.5
