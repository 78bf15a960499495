"""The inputs cpp_reference.cpp computes its figures at (kept in step with it by hand)."""

import numpy as np

Q = np.array([0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0])
V = np.array([0.1, -0.2, 0.3, -0.1, 0.2, 0.05, -0.3])
A = np.array([0.5, -0.3, 0.2, 0.1, -0.4, 0.3, 0.2])
TAU = np.array([1.0, 20.0, -2.0, 5.0, 0.5, -1.0, 0.2])


def hold_controller_settings(cfmpc):
    """examples/02_mpc_loop.cpp's settings: position and velocity costs, the barrier, one iteration."""
    settings = cfmpc.ControllerSettings()
    settings.ocp.running = cfmpc.MotionWeights(position=500.0, velocity=0.5, state_limits=50.0)
    settings.ocp.terminal = settings.ocp.running
    settings.ocp.control_weight = 5e-4
    settings.ocp.barrier.weight = 5.0
    settings.ocp.barrier.links = [1, 2, 3, 4, 5, 6, 7]
    settings.solver.max_iterations = 1
    return settings


def hold_controller(cfmpc, model):
    """The Controller of cpp_reference.cpp: holding the flange where it is at Q."""
    position = cfmpc.frame_placement(model, Q, "lwr_flange").translation
    return cfmpc.Controller(model, hold_controller_settings(cfmpc), cfmpc.hold(position)), position


# cpp_reference.cpp --estimation: the obstacle scenario's box, and the flange sent at it in a second
# (link 3 lands on the box), with the estimator on the joint torques and the base sensor.
ESTIMATION_PERIODS = 1600
ESTIMATION_TARGET = np.array([0.74, 0.0, 0.60])


def estimation_box(cfmpc):
    return cfmpc.Obstacle.box("box", [0.275, 0.0, 0.5225], None, [0.05, 0.15, 0.0225], cfmpc.ContactMaterial(1e4, 50.0))


def estimation_controller(cfmpc, model):
    """The hold controller of cpp_reference.cpp, its reference a hold, a line onto the box, a hold."""
    start = cfmpc.frame_placement(model, Q, "lwr_flange").translation
    references = cfmpc.PiecewiseTrajectory([
        cfmpc.segment("hold", 0.0, 0.2, from_=start),
        cfmpc.segment("line", 0.2, 1.2, from_=start, to=ESTIMATION_TARGET),
        cfmpc.segment("hold", 1.2, 1e9, from_=ESTIMATION_TARGET),
    ])
    return cfmpc.Controller(model, hold_controller_settings(cfmpc), references)


def estimation_settings(cfmpc):
    settings = cfmpc.ProprioceptiveContactEstimatorSettings()
    settings.base_sensor = True
    settings.tare_time = 0.15
    return settings


# cpp_reference.cpp --mujoco: a small table whose top is 2 mm into the flange's link (7) at Q (its
# lowest point is at z = 0.506 m), and a fixed command g(Q) + push.
MUJOCO_STEPS = 20
MUJOCO_PUSH = np.array([0.5, -1.0, 0.25, 0.75, -0.125, 0.0625, 0.03125])


def mujoco_table(cfmpc):
    return cfmpc.Obstacle.box("table", [0.6, 0.0, 0.498], None, [0.05, 0.05, 0.01], cfmpc.ContactMaterial(1e4, 50.0))
