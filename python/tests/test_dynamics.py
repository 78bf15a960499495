import numpy as np
import pytest

import cfmpc
from reference_inputs import A, Q, TAU, V


def test_mass_matrix_is_symmetric_positive_definite(model):
    M = cfmpc.crba(model, Q)
    assert M.shape == (7, 7) and M.dtype == np.float64
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_mass_matrix_equals_rnea_columns(model):
    zero = np.zeros(7)
    bias = cfmpc.rnea(model, Q, zero, zero)
    columns = np.column_stack([cfmpc.rnea(model, Q, zero, np.eye(7)[i]) - bias for i in range(7)])
    np.testing.assert_allclose(columns, cfmpc.crba(model, Q), atol=1e-10)
    np.testing.assert_allclose(bias, cfmpc.gravity_torque(model, Q), atol=1e-10)


def test_kernels_match_the_cpp_program(model, cpp_reference):
    np.testing.assert_allclose(cfmpc.crba(model, Q), cpp_reference["M"], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(cfmpc.rnea(model, Q, V, A), cpp_reference["rnea"], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(cfmpc.forward_dynamics(model, Q, V, TAU), cpp_reference["ddq"], rtol=1e-12, atol=1e-12)


def test_forward_dynamics_inverts_rnea(model):
    ddq = cfmpc.forward_dynamics(model, Q, V, TAU)
    np.testing.assert_allclose(cfmpc.rnea(model, Q, V, ddq), TAU, atol=1e-9)


def _central_difference(f, x, eps=1e-6):
    columns = []
    for i in range(x.size):
        step = np.zeros_like(x)
        step[i] = eps
        columns.append((f(x + step) - f(x - step)) / (2 * eps))
    return np.column_stack(columns)


def test_forward_dynamics_derivatives_against_finite_differences(model):
    forces = [cfmpc.PointForce(4, [0.0, 0.05, 0.1], [3.0, -2.0, 5.0])]
    ddq, ddq_dq, ddq_dv, ddq_dtau = cfmpc.forward_dynamics_derivatives(model, Q, V, TAU, forces)
    np.testing.assert_allclose(ddq, cfmpc.forward_dynamics(model, Q, V, TAU, forces), atol=1e-12)
    fd_q = _central_difference(lambda q: cfmpc.forward_dynamics(model, q, V, TAU, forces), Q)
    fd_v = _central_difference(lambda v: cfmpc.forward_dynamics(model, Q, v, TAU, forces), V)
    fd_tau = _central_difference(lambda t: cfmpc.forward_dynamics(model, Q, V, t, forces), TAU)
    scale = 1.0 + np.abs(fd_q).max()
    np.testing.assert_allclose(ddq_dq, fd_q, atol=1e-5 * scale)
    np.testing.assert_allclose(ddq_dv, fd_v, atol=1e-6 * (1.0 + np.abs(fd_v).max()))
    np.testing.assert_allclose(ddq_dtau, fd_tau, atol=1e-6 * (1.0 + np.abs(fd_tau).max()))
    np.testing.assert_allclose(ddq_dtau, np.linalg.inv(cfmpc.crba(model, Q)), atol=1e-9)


def test_rnea_derivatives_against_finite_differences(model):
    tau, dtau_dq, dtau_dv, M = cfmpc.rnea_derivatives(model, Q, V, A)
    np.testing.assert_allclose(tau, cfmpc.rnea(model, Q, V, A), atol=1e-12)
    np.testing.assert_allclose(M, cfmpc.crba(model, Q), atol=1e-12)
    np.testing.assert_allclose(dtau_dq, _central_difference(lambda q: cfmpc.rnea(model, q, V, A), Q), atol=1e-5)
    np.testing.assert_allclose(dtau_dv, _central_difference(lambda v: cfmpc.rnea(model, Q, v, A), V), atol=1e-6)


def test_frame_jacobian_against_finite_differences(model):
    J = cfmpc.frame_jacobian(model, Q, "lwr_flange")
    assert J.shape == (6, 7)
    fd = _central_difference(lambda q: cfmpc.frame_placement(model, q, "lwr_flange").translation, Q)
    np.testing.assert_allclose(J[:3], fd, atol=1e-8)
    placement = cfmpc.frame_placement(model, Q, "lwr_flange")
    R = placement.rotation
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(placement.homogeneous()[:3, 3], placement.translation)


def test_data_is_reused_and_readable(model):
    data = cfmpc.Data(model)
    cfmpc.forward_dynamics_derivatives(model, Q, V, TAU, data=data)
    assert data.ddq_dq.shape == (7, 7) and data.Minv.shape == (7, 7)
    assert len(cfmpc.forward_kinematics(model, Q, V, data=data).link_placements) == 8


def test_any_float64_convertible_input_is_accepted(model):
    M = cfmpc.crba(model, Q)
    np.testing.assert_array_equal(cfmpc.crba(model, list(Q)), M)
    np.testing.assert_allclose(cfmpc.crba(model, Q.astype(np.float32)), M, atol=1e-5)
    strided = np.zeros((7, 2))
    strided[:, 0] = Q
    np.testing.assert_array_equal(cfmpc.crba(model, strided[:, 0]), M)  # a non-contiguous view
    np.testing.assert_array_equal(cfmpc.crba(model, np.zeros(7, dtype=int)), cfmpc.crba(model, np.zeros(7)))
    R = cfmpc.frame_placement(model, Q, "lwr_flange").rotation
    t = cfmpc.Transform(np.asfortranarray(R), [1, 2, 3])
    np.testing.assert_array_equal(t.rotation, R)  # column-major in, the same matrix out


@pytest.mark.parametrize("bad, message", [
    (np.zeros(6), r"q: expected shape \(7,\), got \(6,\)"),
    (np.zeros((7, 1)), r"q: expected shape \(7,\), got \(7, 1\)"),
    ("seven", r"q: expected an array of numbers"),
    (None, r"q: expected an array of numbers, got None"),
    (np.full(7, np.nan), r"q: contains NaN or infinity"),
])
def test_bad_q_is_a_value_error_naming_it(model, bad, message):
    with pytest.raises(ValueError, match=message):
        cfmpc.crba(model, bad)


def test_bad_arguments_of_the_other_kernels(model):
    with pytest.raises(ValueError, match=r"tau: expected shape \(7,\)"):
        cfmpc.forward_dynamics(model, Q, V, np.zeros(3))
    with pytest.raises(ValueError, match=r"v: contains NaN"):
        cfmpc.rnea(model, Q, np.full(7, np.inf), A)
    with pytest.raises(ValueError, match=r"forces\[0\]: link 9"):
        cfmpc.rnea(model, Q, V, A, [cfmpc.PointForce(9, [0, 0, 0], [1, 0, 0])])
    with pytest.raises(ValueError, match=r"point: expected shape \(3,\)"):
        cfmpc.PointForce(1, [0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="frame: index 999"):
        cfmpc.frame_jacobian(model, Q, 999)
    with pytest.raises(ValueError, match="data: built for a model with 7 joints, this one has 6"):
        small = cfmpc.load_urdf_from_string(_six_link_urdf())
        cfmpc.crba(small, np.zeros(6), data=cfmpc.Data(model))


def _six_link_urdf():
    links = ["<link name='l0'/>"]
    joints = []
    for k in range(1, 7):
        links.append(f"<link name='l{k}'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>")
        joints.append(f"<joint name='j{k}' type='revolute'><parent link='l{k-1}'/><child link='l{k}'/>"
                      f"<origin xyz='0 0 0.1'/><axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='10' velocity='1'/></joint>")
    return "<robot name='six'>" + "".join(links + joints) + "</robot>"
