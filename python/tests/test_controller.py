import numpy as np
import pytest

import cfmpc
from reference_inputs import Q, hold_controller, hold_controller_settings


def _state(q=Q):
    return np.concatenate([q, np.zeros(7)])


def test_hold_update_matches_the_cpp_program(model, cpp_reference):
    controller, position = hold_controller(cfmpc, model)
    np.testing.assert_array_equal(position, cpp_reference["hold_position"])
    for k in range(cpp_reference["updates"]):
        command = controller.update(1e-3 * k, _state())
    assert command.status == cfmpc.ControllerStatus.Ok
    assert cpp_reference["status"] == cfmpc.controller_status_name(command.status)
    np.testing.assert_allclose(command.torque, cpp_reference["torque"], rtol=1e-12, atol=1e-12)
    assert command.cost == pytest.approx(cpp_reference["cost"], rel=1e-12)


def test_hold_command_shapes_and_gravity(model):
    controller, _ = hold_controller(cfmpc, model)
    command = controller.update(0.0, _state())
    assert command.status == cfmpc.ControllerStatus.Ok
    assert command.torque.shape == (7,) and command.torque.dtype == np.float64
    assert command.feedback_gain.shape == (7, 14) and command.state.shape == (14,)
    assert np.all(np.isfinite(command.torque))
    assert len(command.feedback_status) == 8
    # At rest on its reference, the arm mostly needs its gravity torque.
    np.testing.assert_allclose(command.torque, cfmpc.gravity_torque(model, Q), atol=2.0)
    policy = controller.compute_policy_torque(command, _state())
    assert policy.shape == (7,)


def test_feedback_becomes_a_spring_and_a_bad_link_is_rejected(model):
    controller, _ = hold_controller(cfmpc, model)
    placements = cfmpc.forward_kinematics(model, Q).link_placements
    point = placements[3].translation
    touch = cfmpc.ContactFeedback(3, point, [0.0, 0.0, 5.0])
    command = controller.update(0.0, _state(), [touch])
    assert command.status == cfmpc.ControllerStatus.Ok
    assert command.active_contacts == 1
    command = controller.update(1e-3, _state(), [cfmpc.ContactFeedback(12, point, [0.0, 0.0, 5.0])])
    assert command.status == cfmpc.ControllerStatus.FeedbackRejected
    assert command.feedback_status[0] == cfmpc.ContactFeedbackStatus.UnknownLink


def test_nan_state_gives_the_safe_command(model):
    controller, _ = hold_controller(cfmpc, model)
    controller.update(0.0, _state())
    command = controller.update(1e-3, np.full(14, np.nan))
    assert command.status == cfmpc.ControllerStatus.NonFiniteState
    assert np.all(np.isfinite(command.torque))


def test_wrong_shapes_are_value_errors(model):
    controller, _ = hold_controller(cfmpc, model)
    with pytest.raises(ValueError, match=r"measured_state: expected shape \(14,\), got \(7,\)"):
        controller.update(0.0, Q)
    with pytest.raises(ValueError, match=r"known_torque: expected shape \(7,\)"):
        controller.update(0.0, _state(), None, np.zeros(3))
    with pytest.raises(ValueError, match=r"point: expected shape \(3,\)"):
        cfmpc.ContactFeedback(3, [0.0, 0.0], [0.0, 0.0, 1.0])


def test_bad_settings_are_value_errors_with_the_cpp_message(model):
    settings = hold_controller_settings(cfmpc)
    settings.ocp.horizon = 0
    with pytest.raises(ValueError, match="horizon"):
        cfmpc.Controller(model, settings, cfmpc.hold([0.5, 0.0, 0.5]))
    settings = hold_controller_settings(cfmpc)
    settings.ocp.end_effector_frame = "no_such_frame"
    with pytest.raises(ValueError, match="no_such_frame"):
        cfmpc.Controller(model, settings, cfmpc.hold([0.5, 0.0, 0.5]))
    with pytest.raises(ValueError, match="overlap|backwards|start|end"):
        cfmpc.PiecewiseTrajectory([cfmpc.segment("hold", 2.0, 1.0, from_=[0, 0, 0])])


def test_nested_settings_are_edited_in_place():
    settings = cfmpc.ControllerSettings()
    settings.ocp.barrier.weight = 7.0
    settings.solver.max_iterations = 3
    assert settings.ocp.barrier.weight == 7.0 and settings.solver.max_iterations == 3
    with pytest.raises(ValueError, match=r"desired_force: expected shape \(3,\)"):
        settings.ocp.regulation.desired_force = [1.0, 2.0]
