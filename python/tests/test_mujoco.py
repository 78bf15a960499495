"""The MuJoCo plant from Python (where cfmpc is built with it): stepped as the built-in Simulator is,
its steps equal the C++ plant's bit for bit; bad files and settings are ValueErrors with the C++
message."""

import numpy as np
import pytest

import cfmpc
from reference_inputs import MUJOCO_PUSH, MUJOCO_STEPS, Q, mujoco_table

pytestmark = pytest.mark.skipif(not hasattr(cfmpc, "MujocoPlant"), reason="cfmpc was built without the MuJoCo plant")


def test_steps_equal_the_cpp_plant_bit_for_bit(model, model_path, cpp_mujoco_reference):
    plant = cfmpc.MujocoPlant(model, model_path, [mujoco_table(cfmpc)])
    assert isinstance(plant, cfmpc.Plant) and plant.control_period == 1e-3
    plant.reset(Q)
    command = cfmpc.gravity_torque(model, Q) + MUJOCO_PUSH
    np.testing.assert_array_equal(command, cpp_mujoco_reference["command"])
    reference = cpp_mujoco_reference["steps"]
    assert len(reference) == MUJOCO_STEPS
    for expected in reference:
        step = plant.step(command)
        assert step.status == cfmpc.PlantStatus.Ok
        assert step.time == expected["time"]
        for name in ("q", "v", "applied_torque", "joint_torque", "base_wrench"):
            np.testing.assert_array_equal(getattr(step, name), expected[name], err_msg=name)
        assert [c.link for c in step.contacts] == [c["link"] for c in expected["contacts"]]
        for c, e in zip(step.contacts, expected["contacts"]):
            np.testing.assert_array_equal(c.point, e["point"])
            np.testing.assert_array_equal(c.force, e["force"])
    # The table's top is 2 mm into the flange's link: MuJoCo pushes it up.
    assert [c.link for c in step.contacts] == [7] and step.contacts[0].force[2] > 0.0
    assert plant.time == step.time and plant.last.time == step.time


def test_a_python_loop_steps_mujoco_as_it_steps_the_simulator(model, model_path):
    from reference_inputs import hold_controller

    settings = cfmpc.MujocoPlantSettings()
    settings.plant.feedback.mode = cfmpc.FeedbackMode.GroundTruth
    plant = cfmpc.MujocoPlant(model, model_path, [], settings)
    assert plant.settings.plant.feedback.mode == cfmpc.FeedbackMode.GroundTruth
    plant.reset(Q)
    controller, position = hold_controller(cfmpc, model)
    step = plant.last
    for _ in range(30):
        command = controller.update(step.time, step.x, step.feedback)
        step = plant.step(command.torque)
    assert step.status == cfmpc.PlantStatus.Ok and step.contacts == []
    np.testing.assert_allclose(cfmpc.frame_placement(model, step.q, "lwr_flange").translation, position, atol=5e-3)
    assert plant.body_of_link(0) >= 0 and plant.body_of_link(7) > plant.body_of_link(1)
    with pytest.raises(ValueError, match="link: 8"):
        plant.body_of_link(8)
    with pytest.raises(ValueError, match=r"command: expected shape \(7,\)"):
        plant.step(np.zeros(6))
    assert plant.step(np.full(7, np.nan)).status == cfmpc.PlantStatus.InvalidCommand
    with pytest.raises(ValueError, match="q: contains NaN"):
        plant.reset(np.full(7, np.nan))


def test_make_plant_builds_the_mujoco_plant_of_a_scenario(model, model_path):
    from conftest import SOURCE_DIR

    scenario = cfmpc.load_scenario(str(SOURCE_DIR / "examples" / "scenarios" / "obstacle.yaml"),
                                   ["plant.engine=mujoco", "duration=0.01"])
    plant = cfmpc.make_plant(scenario, model)
    assert isinstance(plant, cfmpc.MujocoPlant)
    plant.reset(scenario.initial_q)
    assert plant.step(cfmpc.gravity_torque(model, scenario.initial_q)).status == cfmpc.PlantStatus.Ok


def test_bad_files_and_settings_are_value_errors_with_the_cpp_message(model, model_path, tmp_path):
    with pytest.raises(ValueError, match="MujocoPlant: cannot read '.*no_such.urdf'"):
        cfmpc.MujocoPlant(model, str(tmp_path / "no_such.urdf"))
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='r'><link name='a'/><joint name='j' type='revolute'></robot>")
    with pytest.raises(ValueError, match="MujocoPlant: MuJoCo cannot load"):
        cfmpc.MujocoPlant(model, str(broken))
    settings = cfmpc.MujocoPlantSettings()
    settings.impedance = 1.5
    with pytest.raises(ValueError, match="impedance = 1.5"):
        cfmpc.MujocoPlant(model, model_path, [], settings)
    settings = cfmpc.MujocoPlantSettings()
    settings.plant.sub_steps = 0
    with pytest.raises(ValueError, match="sub_steps"):
        cfmpc.MujocoPlant(model, model_path, [], settings)
    assert cfmpc.MujocoPlantSettings.minimum_impedance == 0.01


def test_contact_parameters_are_the_cpp_mapping():
    p = cfmpc.mujoco_contact_parameters(cfmpc.ContactMaterial(1e4, 50.0, 0.5), 2.0, 0.05)
    # κ = k Â (1 − d), β = d_material Â (1 − d) as MuJoCo's direct solref (−κ, −β); solimp (d, d, ...).
    assert p.solref == pytest.approx([-1e4 * 2.0 * 0.95, -50.0 * 2.0 * 0.95])
    assert p.solimp[:2] == pytest.approx([0.05, 0.05]) and p.friction == 0.5
