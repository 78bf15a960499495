# Scenario 1 of the paper (§IV-B, Figs. 6-7) on the KUKA LBR iiwa 14 R820 (models/iiwa14.urdf): as
# obstacle.yaml, adapted to the iiwa's geometry only (its axes 2, 4 and 6 turn the other way from the
# LWR's, so the LWR's poses carry over with q2, q4, q6 negated; its links are longer and thicker).
# The end effector is sent, by linear interpolation, to a target it cannot reach because an unknown
# box stands in front of the upper arm: reaching forward leans link 3 (the upper arm's end, around
# the elbow) onto the box.
# Motion cost: position and joint velocity only (c_r = 0). With contact feedback a force barrier at
# λ_max = 15 N on all links keeps the contact gentle; with --no-contact-feedback the OCP knows nothing
# of the contact and the force grows with the position error.
#
#   cfmpc_scenario examples/scenarios/iiwa_obstacle.yaml [--no-contact-feedback]
#
# Figures: max_contact_force_N is the largest true |λ| on metrics.body_links (all seven links).
name: iiwa_obstacle
model: ../../models/iiwa14.urdf  # relative to this file
duration: 14.0                  # [s]
initial_q: [0.0, 0.4, 0.0, -1.4, 0.0, 0.6, 0.0]   # [rad]; flange at (0.638, 0, 0.563) m
controller:
  horizon: 5                    # T; 125 ms with Δt = 25 ms, the paper's choice (§IV-A.1)
  time_step: 0.025              # Δt [s]
  integrator: explicit          # eq. (10b); measured against semi_implicit in README.md
  end_effector_frame: iiwa_flange
  solver_iterations: 1          # Box-FDDP iterations per 1 ms update (warm-started)
  environment_stiffness: 3500   # k_env [N/m] of the controller's spring model (§IV-A.2)
  use_contact_feedback: true
  # Beyond the paper, for objects stiffer than k_env (docs/notes/rigid-contacts.md): one-sided springs
  # (1 N smoothing) that outlive their feedback by 0.3 s, so that a link bouncing off a rigid box
  # comes back to it knowing where it is; and each spring's stiffness estimated from its feedback
  # (force against the point's displacement, prior k_env worth 5 N), from k_env up to the stiffest a
  # 25 ms node carries on the contact's effective mass, m_eff (1.3/Δt)². Without it the box at
  # 1e5 N/m and above rings or bounces (README.md, "Rigid obstacles"); the paper's model is
  # contact_model: {} (all off). A box that grips the link (MuJoCo's own rigid contact with friction)
  # needs the friction model as well, `friction_coefficient: 0.5` here; it is off because it makes the
  # proprioceptive feedback's obstacle worse (README.md, "Friction at the contact").
  contact_model: {smoothing_force: 1.0, persistence: 0.3, estimate_stiffness: true, prior_force: 5.0,
                  maximum_step_frequency: 1.3}
  update_mode: lock_step
  running:  {position: 500.0, velocity: 0.5, state_limits: 50.0}   # c_p, c_v; c_r = 0
  terminal: {position: 500.0, velocity: 0.5, state_limits: 50.0}
  control_weight: 0.0005        # c_u of c_u‖u − g(q)‖²
  control_reference: gravity
  barrier:                      # eq. (16) on γ_set = {1..7}
    weight: 5.0
    links: [1, 2, 3, 4, 5, 6, 7]
    maximum_force: 15.0         # λ_max [N]
    smoothing_scale: 0.9        # b: the C¹ form starts at b λ_max = 13.5 N
    form: continuously_differentiable
    on_terminal: true

reference:
  origin: world
  segments:
    - {kind: hold, start: 0.0, end: 1.0, position: [0.638203, 0.0, 0.563053]}
    # 15 cm forward and up (the LWR's offsets): reachable by the free arm, out of reach once link 3
    # rests on the box.
    - {kind: line, start: 1.0, end: 9.0, from: [0.638203, 0.0, 0.563053], to: [0.79, 0.0, 0.63]}
    - {kind: hold, start: 9.0, end: 14.0, position: [0.79, 0.0, 0.63]}

world:
  obstacles:
    # A low box in front of the elbow, x from 0.22 to 0.32 m, its top (0.555 m) 6 cm below link 4's
    # elbow housing at initial_q, and above link 2: leaning forward (q2 up), link 3's end drops onto it
    # first (at q2 = 0.55 it is 1 cm lower than link 4 over the box). Its true stiffness as in
    # obstacle.yaml: 1e4 N/m with 50 N s/m, a padded rigid object, stiffer than the controller's k_env.
    - name: box
      type: box
      center: [0.27, 0.0, 0.5325]
      half_extents: [0.05, 0.15, 0.0225]
      material: {stiffness: 1.0e4, damping: 50.0}

# The offset-free MPC (docs/notes/model-errors.md): the robot's loop estimates from the joint torque
# sensors what the controller's model of the links gets wrong (an unknown tool or payload, links
# heavier than the datasheet) and the controller predicts with it. Before the task the arm runs a
# load-data determination (where the tool is mounted: without the world's obstacles and hands):
# turned 0.9 rad about joint 1, it holds six poses (obstacle.yaml's, q2, q4, q6 negated for the iiwa's axes) that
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
  mode: estimator               # MCP-EP's published rates, latency and noise (the channel's defaults)
  seed: 1
  # With mode: proprioceptive (--set feedback.mode=proprioceptive) the feedback is estimated from the
  # arm's own sensors; base_sensor: true adds the force/torque sensor under the base (the paper's
  # setup) to the joint torques, which alone cannot size this push (README.md, "Feedback from the
  # arm's own sensors").
  proprioceptive:
    base_sensor: false

plant:
  sub_steps: 10                 # 0.1 ms

metrics:
  body_links: [1, 2, 3, 4, 5, 6, 7]

log_every: 5
