import numpy as np
import pytest

import cfmpc


def test_model_dimensions_and_names(model):
    assert model.nq == 7 and model.nv == 7
    assert model.num_links == 8
    assert len(model.link_names) == 8 and len(model.joint_names) == 7
    assert "lwr_flange" in model.frame_names
    assert model.has_frame("lwr_flange")
    frame = model.frames[model.frame_index("lwr_flange")]
    assert 1 <= frame.link <= 7


def test_limits_are_float64_arrays(model):
    for limits in (model.position_lower, model.position_upper, model.velocity_limit, model.effort_limit):
        assert isinstance(limits, np.ndarray) and limits.dtype == np.float64 and limits.shape == (7,)
    assert np.all(model.position_lower < model.position_upper)
    assert np.all(model.effort_limit > 0)
    np.testing.assert_allclose(model.gravity, [0.0, 0.0, -9.81])


def test_clamp_to_effort_limits(model):
    clamped = model.clamp_to_effort_limits(10 * model.effort_limit)
    np.testing.assert_array_equal(clamped, model.effort_limit)


def test_with_gravity_copies(model):
    zero_g = model.with_gravity([0, 0, 0])
    assert np.all(zero_g.gravity == 0) and model.gravity[2] == -9.81
    with pytest.raises(ValueError, match=r"gravity: expected shape \(3,\), got \(2,\)"):
        model.with_gravity([0, 0])


def test_missing_urdf_is_a_value_error_naming_the_file(tmp_path):
    missing = tmp_path / "nothing.urdf"
    with pytest.raises(ValueError, match="nothing.urdf"):
        cfmpc.load_urdf(str(missing))


def test_malformed_urdf_is_a_value_error():
    with pytest.raises(ValueError):
        cfmpc.load_urdf_from_string("<robot name='x'><link name='a'></robot>")


def test_unknown_frame_names_the_known_ones(model):
    with pytest.raises(ValueError, match="lwr_flange"):
        model.frame_index("no_such_frame")
