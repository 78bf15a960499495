import math

import numpy as np
import pytest

import cfmpc
from conftest import SOURCE_DIR

OBSTACLE = str(SOURCE_DIR / "examples" / "scenarios" / "obstacle.yaml")
# Short, and without the 27 s load-data determination before t = 0.
SHORT = ["duration=0.3", "disturbance.enabled=false"]


def test_load_scenario_with_overrides():
    scenario = cfmpc.load_scenario(OBSTACLE, SHORT)
    assert scenario.name == "obstacle" and scenario.duration == pytest.approx(0.3)
    assert scenario.initial_q.shape == (7,)
    assert scenario.controller.ocp.horizon == 5
    assert scenario.controller.ocp.barrier.links == [1, 2, 3, 4, 5, 6, 7]
    assert scenario.model_path.endswith("lwr4plus.urdf")
    assert len(scenario.reference) == 3 and len(scenario.obstacles) == 1


def test_short_obstacle_run_returns_a_summary(tmp_path):
    scenario = cfmpc.load_scenario(OBSTACLE, SHORT)
    run = cfmpc.run_scenario(scenario, output_directory=str(tmp_path), record_every=10)
    summary = run.summary.to_dict()
    assert summary["name"] == "obstacle"
    assert summary["updates"] == 300
    assert summary["status_counts"] == {"ok": 300} == run.summary.status_counts
    assert summary["max_contact_force_N"] == pytest.approx(0.0)  # the box is met at 5.1 s
    assert run.summary.updates == 300 and not run.summary.plant_failed
    assert (tmp_path / "summary.json").exists() and (tmp_path / "log.csv").exists()
    record = run.record
    assert record["time"].shape == (30,)
    assert record["end_effector"].shape == (30, 3) and record["contact_force"].shape == (30, 8, 3)
    assert np.all(record["status"] == int(cfmpc.ControllerStatus.Ok))
    np.testing.assert_allclose(record["end_effector"], record["reference_position"], atol=5e-3)
    assert "obstacle" in run.summary.to_text()


def test_scenario_errors_are_value_errors():
    with pytest.raises(ValueError, match="no_such.yaml"):
        cfmpc.load_scenario(str(SOURCE_DIR / "no_such.yaml"))
    with pytest.raises(ValueError, match="duration"):
        cfmpc.load_scenario(OBSTACLE, ["duration=-1"])
    with pytest.raises(ValueError, match="KEY=VALUE"):
        cfmpc.load_scenario(OBSTACLE, ["duration"])
    with pytest.raises(ValueError, match="controller.no_such_key"):
        cfmpc.load_scenario(OBSTACLE, ["controller.no_such_key=1"])
    scenario = cfmpc.load_scenario(OBSTACLE, SHORT)
    with pytest.raises(ValueError, match=r"initial_q: expected shape \(7,\)"):
        scenario.initial_q = [0.0, 0.0]


def test_make_plant_runs_the_scenario_on_it():
    scenario = cfmpc.load_scenario(OBSTACLE, ["duration=0.05", "disturbance.enabled=false"])
    model = cfmpc.load_urdf(scenario.model_path)
    plant = cfmpc.make_plant(scenario, model)
    run = cfmpc.run_scenario_on(scenario, plant, record_every=0)
    assert run.summary.updates == 50 and run.record["time"].shape == (0,)
    assert math.isclose(plant.last.time, 0.05, abs_tol=1e-9)


def test_the_estimation_settings_of_a_file():
    scenario = cfmpc.load_scenario(OBSTACLE)
    assert scenario.disturbance_estimation
    assert scenario.disturbance.gravity.links == [2, 3, 4, 5, 6, 7] and scenario.disturbance.gravity.payload_link == 7
    assert scenario.disturbance.learn_in_contact
    assert scenario.joint_torque_feedback.time_constant == 0.002 and scenario.joint_torque_feedback.limit == 2.0
    scenario.joint_torque_feedback = None
    assert scenario.joint_torque_feedback is None
    scenario = cfmpc.load_scenario(OBSTACLE, SHORT + ["feedback.mode=proprioceptive",
                                                      "feedback.proprioceptive.base_sensor=true"])
    channel = scenario.plant.feedback
    assert channel.mode == cfmpc.FeedbackMode.Proprioceptive and channel.proprioceptive.base_sensor
    channel.proprioceptive.tare_time = 0.5  # nested settings edited in place
    assert scenario.plant.feedback.proprioceptive.tare_time == 0.5
    # The channel's settings are an estimator's settings: a Python loop can run the same estimator.
    model = cfmpc.load_urdf(scenario.model_path)
    estimator = cfmpc.ProprioceptiveContactEstimator(model, scenario.plant.feedback.proprioceptive)
    assert estimator.settings.base_sensor and estimator.settings.tare_time == 0.5
