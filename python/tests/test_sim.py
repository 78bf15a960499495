import numpy as np
import pytest

import cfmpc
from reference_inputs import Q, hold_controller


def test_simulator_under_the_controller_holds_still(model):
    robot = cfmpc.Simulator(model)
    robot.reset(Q)
    controller, position = hold_controller(cfmpc, model)
    step = robot.last
    for _ in range(50):
        command = controller.update(step.time, step.x, step.feedback)
        step = robot.step(command.torque)
    assert step.status == cfmpc.PlantStatus.Ok
    assert step.time == pytest.approx(0.05)
    np.testing.assert_allclose(cfmpc.frame_placement(model, step.q, "lwr_flange").translation, position, atol=2e-3)
    assert step.applied_torque.shape == (7,)


def test_simulator_box_contact_and_feedback(model):
    box = cfmpc.Obstacle.box("box", [0.275, 0.0, 0.5225], None, [0.05, 0.15, 0.0225], cfmpc.ContactMaterial(1e4, 50.0))
    settings = cfmpc.SimulatorSettings()
    settings.plant.feedback.mode = cfmpc.FeedbackMode.GroundTruth
    robot = cfmpc.Simulator(model, [box], settings)
    robot.reset(Q)
    step = robot.step(cfmpc.gravity_torque(model, Q))
    assert step.contacts == [] and step.feedback == []
    with pytest.raises(ValueError, match=r"command: expected shape \(7,\)"):
        robot.step(np.zeros(3))
    assert robot.step(np.full(7, np.nan)).status == cfmpc.PlantStatus.InvalidCommand
    with pytest.raises(ValueError, match="q: contains NaN"):
        robot.reset(np.full(7, np.nan))


def test_feedback_channel_reports_a_true_contact(model):
    settings = cfmpc.ContactFeedbackChannelSettings()
    settings.mode = cfmpc.FeedbackMode.GroundTruth
    channel = cfmpc.ContactFeedbackChannel(model, settings)
    channel.reset(0.0)
    truth = cfmpc.TrueContact()
    truth.link, truth.point, truth.force = 3, [0.3, 0.0, 0.5], [0.0, 0.0, 4.0]
    for k in range(1, 5):
        channel.update(1e-3 * k, [truth])
    assert channel.in_contact(3)
    (feedback,) = channel.feedback
    assert feedback.link == 3
    np.testing.assert_allclose(feedback.force, truth.force)
