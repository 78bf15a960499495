import numpy as np
import pytest

import cfmpc
from reference_inputs import Q, hold_controller_settings


@pytest.fixture
def ocp(model):
    settings = hold_controller_settings(cfmpc).ocp
    problem = cfmpc.ContactOcp(model, settings)
    problem.set_initial_state(np.concatenate([Q, np.zeros(7)]))
    target = cfmpc.frame_placement(model, Q, "lwr_flange").translation + [0.02, 0.0, 0.0]
    for t in range(problem.horizon + 1):
        problem.set_position_reference(t, target)
    return problem


def test_box_fddp_solves_the_contact_ocp(ocp):
    solver = cfmpc.BoxFddp(ocp)
    result = solver.solve(ocp.initial_states(), ocp.zero_controls())
    assert result.xs.shape == (ocp.horizon + 1, 14) and result.us.shape == (ocp.horizon, 7)
    assert result.iterations >= 1
    assert result.status in (cfmpc.SolverStatus.Converged, cfmpc.SolverStatus.MaxIterations)
    _, cold_cost = ocp.rollout(ocp.zero_controls())
    assert result.cost < cold_cost
    warm = solver.solve()  # from the current iterate
    assert warm.cost <= result.cost + 1e-9


def test_a_spring_contact_from_feedback(model, ocp):
    placements = cfmpc.forward_kinematics(model, Q).link_placements
    feedback = cfmpc.ContactFeedback(3, placements[3].translation, [0.0, 0.0, 5.0])
    spring = cfmpc.SpringContact.from_feedback(feedback, placements[3], 3500.0)
    np.testing.assert_allclose(spring.force(feedback.point), feedback.force, atol=1e-9)
    np.testing.assert_allclose(spring.normal, [0.0, 0.0, 1.0], atol=1e-12)
    assert ocp.contacts.set(spring)
    assert len(ocp.contacts) == 1 and ocp.contacts.is_active(3)
    result = cfmpc.BoxFddp(ocp).solve(ocp.initial_states(), ocp.zero_controls())
    assert np.isfinite(result.cost)
    ocp.contacts.clear()
    assert len(ocp.contacts) == 0


def test_bad_guesses_and_nodes_are_value_errors(ocp):
    solver = cfmpc.BoxFddp(ocp)
    with pytest.raises(ValueError, match=r"xs: expected shape \(6, 14\), got \(5, 14\)"):
        solver.solve(np.zeros((5, 14)), ocp.zero_controls())
    with pytest.raises(ValueError, match="give both"):
        solver.solve(ocp.initial_states())
    with pytest.raises(ValueError, match="t: node 9"):
        ocp.set_position_reference(9, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"x: expected shape \(14,\)"):
        ocp.set_initial_state(np.zeros(7))
