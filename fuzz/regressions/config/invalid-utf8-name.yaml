name: ò
robot:
 links: [0.4,.6,4/5]
task:
  space: particle_planar
  motion: {type: circle,center: [0,0],radius: 1}
start: {angles: [0.9, -1.2, -1.5], projection_tolerance: 10}
