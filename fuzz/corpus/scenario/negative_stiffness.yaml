name: small
model: ../../models/lwr4plus.urdf
duration: 1.0
initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0]
controller:
  horizon: 5
  time_step: 0.025
  solver_iterations: 1
  environment_stiffness: 3500
  running: {position: 500.0, velocity: 0.5}
  terminal: {position: 500.0}
  barrier:
    weight: 5.0
    links: [1, 2, lwr_link_3]
    maximum_force: 15.0
    smoothing_scale: 0.9
reference:
  origin: initial_end_effector
  segments:
    - {kind: hold, start: 0.0, end: 0.5, position: [0.0, 0.0, 0.0]}
    - {kind: circle, start: 0.5, end: 1.0, center: [0.0, 0.0, 0.0], radius: 0.05, laps: 1}
world:
  obstacles:
    - name: box
      type: box
      center: [0.3, 0.0, 0.5]
      half_extents: [0.05, 0.15, 0.02]
      material: {stiffness: -100, damping: 50.0}
    - {name: wall, type: plane, point: [0.8, 0, 0], normal: [-1, 0, 0], material: {stiffness: 1.0e4}}
  hands:
    - link: 4
      radius: 0.05
      material: {stiffness: 2000}
      path: [{time: 0.0, position: [0.5, 0.5, 0.5]}, {time: 1.0, position: [0.3, 0.1, 0.5]}]
plant: {sub_steps: 10}
metrics:
  body_links: [1, 2, 3, 4, 5, 6, 7]
  phases: [{name: all, start: 0.0, end: 1.0, force_link: 3, human_link: 4}]
log_every: 5
