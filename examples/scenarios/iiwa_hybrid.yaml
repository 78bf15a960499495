# Scenario 2 of the paper (§IV-C, Figs. 8-9) on the KUKA LBR iiwa 14 R820 (models/iiwa14.urdf): as
# hybrid.yaml, adapted to the iiwa's geometry only (hybrid.yaml's pose with q2, q4, q6 negated, as the
# iiwa's axes 2, 4, 6 turn the other way; the wall, the circle and the hand moved with the arm's
# longer and thicker links). Hybrid motion-force control under multiple contacts.
# The end effector approaches a wall along +x and touches it (~3 s); the contact force along x is
# regulated to 20 N while the end effector runs two laps of a circle in the yz-plane (12.5 s each);
# during the second lap a human hand presses link 3 and the force barrier (15 N on links 1..6)
# yields to it; at the end the force is regulated at a constant pose.
#
#   cfmpc_scenario examples/scenarios/iiwa_hybrid.yaml [--no-contact-feedback]
#
# Figures (metrics.phases), taken every 1 ms control period of the window:
#   position_rmse_cm  = 100 √(mean (e_y² + e_z²)), e = p_ee − p_des: the error in the yz-plane, the
#                       motion-controlled directions (x is force-controlled);
#   force_rmse_N      = √(mean (λ_x − λ_des,x)²), λ the TRUE force of the wall on link 7 (0 while not
#                       touching), λ_des,x = −20 N;
#   max_human_force_N = the largest true |λ| of the hand on link 3.
# max_contact_force_N is the largest true |λ| on links 1..6 (the body; the end effector's regulated
# 20 N contact on link 7 is not counted).
#
# Sign convention: contact feedback carries the force ON the robot. The wall, in front of the robot
# at x = 0.6585 m, pushes the end effector back along −x, so pressing with 20 N (the paper's 20 N at
# the end effector) is λ_des = (−20, 0, 0) with A_d = diag(1, 0, 0).
name: iiwa_hybrid
model: ../../models/iiwa14.urdf
duration: 40.0
initial_q: [0.0, 0.3, 0.0, -1.6, 0.0, -0.3, 0.0]   # flange at (0.6286, 0, 0.6282) m, its z axis along +x

controller:
  horizon: 5
  time_step: 0.025
  integrator: explicit          # eq. (10b); measured against semi_implicit in README.md
  end_effector_frame: iiwa_flange
  solver_iterations: 1
  environment_stiffness: 3500   # k_env [N/m] (§IV-A.2)
  use_contact_feedback: true
  # A 20 ms low-pass on each fed-back force's direction (not in the paper; the magnitude and the point
  # pass as measured): the two-contact estimate's 2 N noise tilts the flange's 20 N by ~3° per
  # estimate, a torque jitter about the flange axis that swung joint 7 (1.4e-4 kg m²) at 1.5 rad/s
  # RMS, peaks 7.4 rad/s, in the hand phase, and past 3x its velocity limit in the soak. With it:
  # 1.0 rad/s RMS, peaks 3.6 (docs/notes/soak.md).
  force_direction_time_constant: 0.02
  # One-sided springs (1 N smoothing; not in the paper): a plan that yields to the hand frees the link
  # instead of the paper's spring pulling it back. In the soak they took seed 2's worst press (link 2,
  # which can hardly yield) from 28.7 to 17.7 N, every update Ok, the other seeds unchanged. The rest
  # of obstacle.yaml's rigid-contact model (persistence, estimated stiffness) made this soft, moving
  # hand worse and is off (docs/notes/rigid-contacts.md).
  contact_model: {smoothing_force: 1.0}
  update_mode: lock_step
  # High c_p, lower c_r. posture (c_q ‖q − q_ref‖², q_ref = initial_q; not in the paper) holds the
  # arm's self-motion, which no other term does: without it the elbow yields to the hand by drifting
  # away from it, and over the soak's 42 presses it walked to joints 2, 3 and 7's limits
  # (docs/notes/soak.md).
  running:  {position: 500.0, orientation: 50.0, velocity: 0.5, state_limits: 50.0, posture: 0.1}
  terminal: {position: 500.0, orientation: 50.0, velocity: 0.5, state_limits: 50.0, posture: 0.1}
  control_weight: 0.0005
  control_reference: gravity
  barrier:                      # eq. (16) on γ_set,1 = {1..6}
    weight: 5.0
    links: [1, 2, 3, 4, 5, 6]
    maximum_force: 15.0
    # b: the C¹ form acts from b λ_max = 12 N. The barrier is a penalty and the fed-back force of a
    # second contact is noisy (±2 N, 0.6 kHz): from 13.5 N (b = 0.9) presses reached 16.1 N in the
    # soak, from 12 N none passed 14.8 N (docs/notes/soak.md).
    smoothing_scale: 0.8
    form: continuously_differentiable
    on_terminal: true
  regulation:                   # eq. (15) on γ_set,2 = {7}
    weight: 1.0
    links: [7]
    selection: [1.0, 0.0, 0.0]  # diag(A_d)
    desired_force: [-20.0, 0.0, 0.0]   # λ_des [N] on the robot (see the sign convention above)
    on_terminal: true

reference:
  origin: world
  # orientation: the flange's at initial_q (the default)
  segments:
    - {kind: hold, start: 0.0, end: 0.5, position: [0.628585, 0.0, 0.628246]}
    # To x = 0.6605: the wall's surface plus the 2 mm that 20 N press into its 1e4 N/m, so that the
    # position and the force costs agree once in contact.
    - {kind: line, start: 0.5, end: 3.5, from: [0.628585, 0.0, 0.628246], to: [0.6605, 0.0, 0.628246]}
    - {kind: hold, start: 3.5, end: 5.9, position: [0.6605, 0.0, 0.628246]}
    # p = c + r (cos φ ŷ + sin φ ẑ), from φ = π/2: each lap starts and ends at the hold position.
    - {kind: circle, start: 5.9, end: 18.4, center: [0.6605, 0.0, 0.578246], radius: 0.05, phase: 1.5707963267948966, laps: 1}
    - {kind: hold, start: 18.4, end: 19.4, position: [0.6605, 0.0, 0.628246]}
    - {kind: circle, start: 19.4, end: 31.9, center: [0.6605, 0.0, 0.578246], radius: 0.05, phase: 1.5707963267948966, laps: 1}
    - {kind: hold, start: 31.9, end: 40.0, position: [0.6605, 0.0, 0.628246]}

world:
  obstacles:
    # A wall with a stiff rubber face: 1e4 N/m, 80 N s/m (stiffer than k_env = 3500 N/m).
    - name: wall
      type: plane
      point: [0.6585, 0.0, 0.0]   # 3 cm ahead of the flange, as in hybrid.yaml
      normal: [-1.0, 0.0, 0.0]
      material: {stiffness: 1.0e4, damping: 80.0}
  hands:
    # The operator's hand comes in from +y onto the middle of link 3, at (0.092, ·, 0.658) m (0.108 m
    # above joint 3, clear of link 2's cylinder), and would press 3 cm deep into a link that did not
    # yield (its surface at y = 0.025 + 0.092 m): 30 N on a 1000 N/m hand (soft tissue).
    - link: 3
      radius: 0.05
      material: {stiffness: 1000.0, damping: 10.0}
      interpolation: smooth
      path:
        - {time: 0.0, position: [0.092, 0.45, 0.658]}
        - {time: 21.0, position: [0.092, 0.30, 0.658]}
        - {time: 23.0, position: [0.092, 0.137, 0.658]}
        - {time: 28.0, position: [0.092, 0.137, 0.658]}
        - {time: 30.5, position: [0.092, 0.45, 0.658]}

# The offset-free MPC (docs/notes/model-errors.md): the robot's loop estimates from the joint torque
# sensors what the controller's model of the links gets wrong (an unknown tool or payload, links
# heavier than the datasheet) and the controller predicts with it. Before the task the arm runs a
# load-data determination (where the tool is mounted: without the world's obstacles and hands):
# turned 0.9 rad about joint 1, it holds six poses (hybrid.yaml's, q2, q4, q6 negated) that
# turn the wrist about its three axes and the shoulder and elbow to three heights (a 2 s move and a
# 2.5 s hold each, 27 s before t = 0). The samples identify every link's mass and first moment
# (links 2-7; link 1 turns about the vertical and has no gravity torque) with the arm's tolerance as
# prior; the estimate is handed on from t = 0, where the torque it predicts is beyond 3 σ (an arm as
# modelled hands on nothing).
disturbance:
  enabled: true
  gravity_links: [2, 3, 4, 5, 6, 7]
  payload_link: 7
  learn_in_contact: true  # the MCP-EP-like channel's force is the truth with 0.01 N of noise
  joint_torque_feedback: {time_constant: 0.002, limit: 2.0}
  calibration:
    poses:
      - [0.9, 0.4, 0.0, -1.4, 0.0, 0.6, 0.0]
      - [0.9, 0.4, 0.0, -1.4, 0.0, -0.6, 0.0]
      - [0.9, 0.4, 0.0, -1.4, 1.2, 0.6, 0.0]
      - [0.9, 0.4, 0.0, -1.4, -1.2, -0.6, 1.5]
      - [0.9, 0.8, 0.5, -1.0, 0.0, 0.6, -1.5]
      - [0.9, 0.0, -0.5, -1.8, 0.8, 0.0, 0.7]

feedback:
  mode: estimator               # MCP-EP: 2.2 kHz, 0.16 cm / 0.01 N with one contact; 0.6 kHz, 1.08 cm / 2 N with two
  seed: 1
  # With mode: proprioceptive (--set feedback.mode=proprioceptive) the feedback comes from the joint
  # torques alone. The tool pushes the wall along its axis, through the wrist's centre: joints 5–7
  # feel nothing, and the same line through the elbow explains the torques as well. The task knows
  # its contact is the tool's: a new contact elsewhere pays 10 (χ²).
  proprioceptive:
    link_penalty: [10, 10, 10, 10, 10, 10, 0]
    base_sensor: false            # true: the base force/torque sensor besides (the paper's setup)

plant:
  sub_steps: 10

metrics:
  body_links: [1, 2, 3, 4, 5, 6]
  phases:
    - {name: circle, start: 5.9, end: 18.4, position_axes: [y, z], force_link: 7, force_axes: [x]}
    - {name: circle_with_human, start: 19.4, end: 31.9, position_axes: [y, z], force_link: 7, force_axes: [x], human_link: 3}
    - {name: constant_pose, start: 33.5, end: 40.0, position_axes: [y, z], force_link: 7, force_axes: [x]}

log_every: 5
