"""The estimation layer from Python: the proprioceptive estimator on the built-in Simulator against the
C++ program on the same loop (bit for bit, and the push it localizes), the observers and the joint
torque feedback against their closed forms, the localizer and the gravity identification against a
known push and a known payload, and bad input."""

import numpy as np
import pytest

import cfmpc
from reference_inputs import (ESTIMATION_PERIODS, Q, estimation_box, estimation_controller,
                              estimation_settings)

ZERO = np.zeros(7)


def _link_point(model, q, link, point_in_link):
    return cfmpc.forward_kinematics(model, q).link_placements[link].act(point_in_link)


def _push_on(model, q, link, toward_link_frame, size):
    """A push of `size` N into link `link`'s surface where the ray toward `toward_link_frame` meets it."""
    surface = cfmpc.ContactParticleFilter(model).surface(link)
    s = surface.project(toward_link_frame)
    placement = cfmpc.forward_kinematics(model, q).link_placements[link]
    force = -size * (placement.rotation @ s.outward_normal)
    return s.point, placement.act(s.point), force


def _weight_wrench(model, q):
    """W_g: every link's weight and its moment about the base origin (world = base frame)."""
    placements = cfmpc.forward_kinematics(model, q).link_placements
    wrench = np.zeros(6)
    for k, link in enumerate(model.links):
        weight = link.inertia.mass * model.gravity
        wrench[:3] += weight
        wrench[3:] += np.cross(placements[k].act(link.inertia.com), weight)
    return wrench


def test_estimator_on_the_simulator_matches_cpp_and_localizes_the_push(model, cpp_estimation_reference):
    reference = cpp_estimation_reference
    robot = cfmpc.Simulator(model, [estimation_box(cfmpc)])
    robot.reset(Q)
    controller = estimation_controller(cfmpc, model)
    estimator = cfmpc.ProprioceptiveContactEstimator(model, estimation_settings(cfmpc))
    step = robot.last
    assert reference["periods"] == ESTIMATION_PERIODS
    for _ in range(ESTIMATION_PERIODS):
        command = controller.update(step.time, step.x)
        step = robot.step(command.torque)
        found = estimator.update(step.time, step.q, step.v, step.joint_torque, step.base_wrench)
        if step.time < estimation_settings(cfmpc).tare_time:
            assert found == [] and not estimator.tared
    assert step.time == reference["time"]
    np.testing.assert_array_equal(step.q, reference["q"])
    np.testing.assert_array_equal(estimator.external_torque, reference["external_torque"])
    np.testing.assert_array_equal(estimator.external_wrench, reference["external_wrench"])
    # The same contact found as C++ finds it, to the last bit.
    assert [f.link for f in found] == [f["link"] for f in reference["found"]]
    for f, r in zip(found, reference["found"]):
        np.testing.assert_array_equal(f.point, r["point"])
        np.testing.assert_array_equal(f.force, r["force"])
    # And it is the push the Simulator applies: link 3 on the box's edge (the controller knows nothing
    # of the box and presses on toward its target, about 137 N at the end). The joint torques alone
    # cannot size a push on link 3, the base sensor does (test_proprioceptive_contact_estimator.cpp);
    # found within 1 % of the force and 5 mm of the point (0.15 % and 0.2 mm in this run).
    (truth,) = step.contacts
    assert truth.link == 3 and [t["link"] for t in reference["truth"]] == [3]
    np.testing.assert_array_equal(truth.force, reference["truth"][0]["force"])
    assert np.linalg.norm(truth.force) > 50.0
    (contact,) = found
    assert contact.link == truth.link
    assert np.linalg.norm(contact.force - truth.force) <= 0.01 * np.linalg.norm(truth.force)
    assert np.linalg.norm(contact.point - truth.point) <= 0.005


def test_estimator_refuses_what_it_cannot_use_and_rejects_bad_shapes(model):
    estimator = cfmpc.ProprioceptiveContactEstimator(model, estimation_settings(cfmpc))
    tau = cfmpc.gravity_torque(model, Q)
    assert not estimator.observe(0.0, Q, ZERO, tau)  # base_sensor set, no base wrench
    assert not estimator.observe(0.0, Q, ZERO, np.full(7, np.nan), np.zeros(6))
    assert estimator.observe(0.0, Q, ZERO, tau, np.zeros(6))
    with pytest.raises(ValueError, match=r"base_wrench: expected shape \(6,\), got \(5,\)"):
        estimator.observe(0.0, Q, ZERO, tau, np.zeros(5))
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\), got \(6,\)"):
        estimator.update(0.0, Q[:6], ZERO, tau)
    with pytest.raises(ValueError, match=r"joint_torque: expected shape \(7,\), got \(7, 1\)"):
        estimator.observe(0.0, Q, ZERO, tau.reshape(7, 1))
    assert estimator.localize(0.0) == [] and estimator.contacts == []
    assert estimator.base_observer_residual.shape == (6,)
    assert cfmpc.ProprioceptiveContactEstimator(model).base_observer_residual is None


def test_bad_settings_are_value_errors_with_the_cpp_message(model):
    settings = estimation_settings(cfmpc)
    settings.tare_time = 0.01  # shorter than the observers' settling, 5 / K_O = 0.05 s
    with pytest.raises(ValueError, match="tare_time"):
        cfmpc.ProprioceptiveContactEstimator(model, settings)
    with pytest.raises(ValueError, match="gain"):
        cfmpc.MomentumObserver(model, cfmpc.MomentumObserverSettings(gain=2000.0))  # K_O Δ ≥ 1
    localizer = cfmpc.ContactParticleFilterSettings()
    localizer.particles_per_contact = 0
    with pytest.raises(ValueError, match="particles_per_contact"):
        cfmpc.ContactParticleFilter(model, localizer)
    gravity = cfmpc.GravityParameterSettings()
    gravity.links = [3, 3]
    with pytest.raises(ValueError, match="link 3 is listed twice"):
        cfmpc.GravityParameterEstimator(model, gravity)
    with pytest.raises(ValueError, match=r"walk_steps: expected shape \(3,\)"):
        localizer.walk_steps = [0.001, 0.01]
    with pytest.raises(ValueError):
        cfmpc.JointTorqueFeedback(0)


def test_momentum_observer_follows_its_discrete_lag_under_a_static_push(model):
    # At rest under a point force f, τ_J = g − Jᵀf and τ_ext = Jᵀf: r_k = τ_ext (1 − (1 − K_O Δ)^k).
    point_in_link, _, force = _push_on(model, Q, 5, np.array([0.1, 0.0, 0.0]), 10.0)
    tau_ext = cfmpc.point_jacobian(model, Q, 5, point_in_link).T @ force
    tau = cfmpc.gravity_torque(model, Q) - tau_ext
    observer = cfmpc.MomentumObserver(model)
    observer.reset(Q, ZERO)
    pole = 1.0 - observer.settings.gain * observer.settings.sample_period
    for k in range(1, 31):
        r = observer.update(Q, ZERO, tau)
        np.testing.assert_allclose(r, tau_ext * (1.0 - pole**k), rtol=0, atol=1e-9)
    assert observer.ok and r.dtype == np.float64 and r.shape == (7,)
    np.testing.assert_allclose(observer.inertia, cfmpc.crba(model, Q), rtol=0, atol=1e-14)
    # A refused sample changes nothing.
    np.testing.assert_array_equal(observer.update(Q, np.full(7, np.nan), tau), r)
    assert not observer.ok
    with pytest.raises(ValueError, match=r"tau: expected shape \(7,\), got \(3,\)"):
        observer.update(Q, ZERO, np.zeros(3))


def test_base_wrench_observer_follows_its_discrete_lag_under_a_static_push(model):
    _, point, force = _push_on(model, Q, 3, np.array([0.0, 0.0, 0.1]), 15.0)
    external = np.concatenate([force, np.cross(point, force)])
    sensor = _weight_wrench(model, Q) + external  # the arm's weight and the push, on its mount
    observer = cfmpc.BaseWrenchObserver(model)
    observer.reset(Q, ZERO)
    pole = 1.0 - observer.settings.gain * observer.settings.sample_period
    for k in range(1, 31):
        r = observer.update(Q, ZERO, sensor)
        np.testing.assert_allclose(r, external * (1.0 - pole**k), rtol=0, atol=1e-9)
    np.testing.assert_allclose(observer.weight, _weight_wrench(model, Q), rtol=0, atol=1e-9)
    assert observer.momentum_matrix.shape == (6, 7)
    with pytest.raises(ValueError, match=r"sensor_wrench: expected shape \(6,\)"):
        observer.update(Q, ZERO, np.zeros(3))


def test_particle_filter_finds_a_push_from_the_joint_torques(model):
    # A push on link 4's side loads joints 1-4: four equations for a point (two) and a force along the
    # normal (one), so the point is determined.
    point_in_link, point, force = _push_on(model, Q, 4, np.array([0.0, 0.1, 0.1]), 12.0)
    tau_ext = cfmpc.point_jacobian(model, Q, 4, point_in_link).T @ force
    settings = cfmpc.ContactParticleFilterSettings()
    settings.friction_coefficient = 0.0  # the push is along the normal
    localizer = cfmpc.ContactParticleFilter(model, settings)
    for _ in range(200):
        found = localizer.update(Q, tau_ext, 1e-3)
    (contact,) = found
    assert contact.link == 4
    assert np.linalg.norm(contact.force - force) <= 0.05 * 12.0
    assert np.linalg.norm(contact.point - point) <= 0.01
    assert localizer.residual_cost < 1.0 < localizer.free_cost
    # The same runs with σ per joint and with (zero-weight) base rows give the same contact.
    again = cfmpc.ContactParticleFilter(model, settings)
    rows = cfmpc.BaseWrenchRows(np.zeros(6), np.full(6, 1e6), np.asfortranarray(np.zeros((6, 7))))
    for _ in range(200):
        found = again.update(Q, tau_ext, 1e-3, np.full(7, settings.residual_noise), rows)
    assert [f.link for f in found] == [4]
    with pytest.raises(ValueError, match=r"joint_coupling: expected shape \(6, 7\), got \(6, 3\)"):
        again.update(Q, tau_ext, 1e-3, None, cfmpc.BaseWrenchRows(np.zeros(6), np.ones(6), np.zeros((6, 3))))
    with pytest.raises(ValueError, match=r"residual_sigma: expected shape \(7,\)"):
        again.update(Q, tau_ext, 1e-3, np.ones(6))
    with pytest.raises(IndexError):
        localizer.surface(99)


def test_link_surface_samples_lie_on_the_links_shapes(model):
    shapes = model.links[4].collision_shapes
    assert shapes and all(isinstance(s, cfmpc.CollisionShape) for s in shapes)
    surface = cfmpc.LinkSurface(shapes, 300, 7)
    assert not surface.empty and surface.area == pytest.approx(sum(s.surface_area() for s in shapes))
    points, normals = surface.sample_points, surface.sample_normals
    assert points.shape == (300, 3) and normals.shape == (300, 3)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-12)
    for p in points[:50]:
        assert min(abs(s.signed_distance(p)) for s in shapes) < 1e-9
    projected = surface.project(points[0] + 0.01 * normals[0])
    np.testing.assert_allclose(projected.point, points[0], atol=1e-9)
    assert cfmpc.LinkSurface([], 1, 1).empty
    with pytest.raises(ValueError, match="no surface"):
        cfmpc.LinkSurface([], 1, 1).project([0.0, 0.0, 0.0])


def _with_payload(model, link, mass, center):
    inertia = model.links[link].inertia
    total = inertia.mass + mass
    com = (inertia.mass * inertia.com + mass * np.asarray(center)) / total
    return model.with_link_inertia(link, cfmpc.Inertia(total, com, inertia.rotational_inertia))


POSES = [Q, [0.9, -0.4, 0.0, 1.4, 0.0, 0.6, 0.0], [0.9, -0.4, 0.0, 1.4, 1.2, -0.6, 0.0],
         [0.9, -0.4, 0.0, 1.4, -1.2, 0.6, 1.5], [0.9, -0.8, 0.5, 1.0, 0.0, -0.6, -1.5], [0.9, 0.0, -0.5, 1.8, 0.8, 0.0, 0.7]]


def test_gravity_identification_finds_a_payload(model):
    truth = _with_payload(model, 7, 1.0, [0.0, 0.0, 0.05])
    samples = [cfmpc.GravitySample(q, cfmpc.gravity_torque(truth, q) - cfmpc.gravity_torque(model, q)) for q in POSES]
    settings = cfmpc.GravityParameterSettings()
    settings.links = [7]
    settings.payload_link = 7
    settings.torque_noise = 0.01
    identified = cfmpc.identify_gravity_parameters(model, settings, samples)
    payload = identified.payload(0)
    assert payload.link == 7 and payload.mass == pytest.approx(1.0, abs=0.02)
    np.testing.assert_allclose(payload.center, [0.0, 0.0, 0.05], atol=0.005)
    # Sample by sample, the same estimate.
    online = cfmpc.GravityParameterEstimator(model, settings)
    for s in samples:
        assert online.add(s.q, s.gravity_error)
    np.testing.assert_array_equal(online.parameters, identified.parameters)
    assert online.samples == len(POSES) and online.covariance().shape == (4, 4)
    q = np.array([0.3, -0.6, 0.2, 1.2, -0.4, 0.5, 0.1])
    np.testing.assert_allclose(online.gravity_error(q), cfmpc.gravity_torque(truth, q) - cfmpc.gravity_torque(model, q),
                               atol=0.02)
    np.testing.assert_array_equal(online.gravity_error_of(q, identified.parameters), online.gravity_error(q))
    assert online.significant_at(q, 3.0)
    assert not online.add(Q, np.full(7, np.nan))
    with pytest.raises(ValueError, match=r"gravity_error: expected shape \(7,\)"):
        online.add(Q, np.zeros(6))
    with pytest.raises(IndexError):
        online.payload(1)


def test_disturbance_estimator_takes_a_heavier_link_out(model):
    # The arm at rest, its link 4 10 % heavier than the model: after the tare d = g(q) − g_true(q).
    link = model.links[4].inertia
    truth = model.with_link_inertia(4, cfmpc.Inertia(1.1 * link.mass, link.com, link.rotational_inertia))
    expected = cfmpc.gravity_torque(model, Q) - cfmpc.gravity_torque(truth, Q)
    settings = cfmpc.DisturbanceEstimatorSettings()
    settings.gravity.links = [2, 3, 4, 5, 6, 7]
    settings.output_time_constant = 0.0
    estimator = cfmpc.DisturbanceEstimator(model, settings)
    estimator.reset(Q, ZERO, 0.0)
    tau = cfmpc.gravity_torque(truth, Q)
    for k in range(1, 1500):
        d = estimator.update(1e-3 * k, Q, ZERO, tau)
    assert estimator.ok and d.shape == (7,)
    np.testing.assert_allclose(d, expected, atol=0.05 * np.abs(expected).max())
    assert estimator.gravity is not None and estimator.gravity.samples > 0
    assert estimator.payload.mass == 0.0
    with pytest.raises(ValueError, match=r"joint_torque: expected shape \(7,\)"):
        estimator.update(1.5, Q, ZERO, tau[:3])


def test_joint_torque_feedback_is_its_low_pass(model):
    settings = cfmpc.JointTorqueFeedbackSettings()
    feedback = cfmpc.JointTorqueFeedback(7, settings)
    applied = np.array([1.0, -2.0, 0.5, 0.0, 3.0, -0.25, 0.1])
    joint_torque = applied - np.array([0.2, -0.3, 0.1, 0.0, 5.0, 0.05, -0.01])  # joint 5 beyond the limit
    alpha = 1.0 - np.exp(-settings.sample_period / settings.time_constant)
    for k in range(1, 6):
        assert feedback.update(applied, joint_torque)
    loss = applied - joint_torque
    np.testing.assert_allclose(feedback.compensation, np.clip(loss * (1.0 - (1.0 - alpha) ** 5), -2.0, 2.0), atol=1e-12)
    assert not feedback.update(np.full(7, np.nan), joint_torque)
    with pytest.raises(ValueError, match=r"applied: expected shape \(7,\)"):
        feedback.update(np.zeros(6), joint_torque)


def test_arrays_of_any_order_and_dtype(model):
    settings = cfmpc.ContactParticleFilterSettings()
    settings.link_penalty = np.arange(7)  # ints become float64
    assert settings.link_penalty.dtype == np.float64
    rows = cfmpc.BaseWrenchRows()
    coupling = np.asfortranarray(np.arange(42, dtype=np.float32).reshape(6, 7))
    rows.joint_coupling = coupling
    np.testing.assert_array_equal(rows.joint_coupling, coupling)
    rows.joint_coupling = np.ascontiguousarray(coupling[:, ::-1])  # a strided, reversed view's copy
    np.testing.assert_array_equal(rows.joint_coupling, coupling[:, ::-1])
    observer = cfmpc.MomentumObserver(model)
    observer.reset(list(Q), np.zeros(7, dtype=np.int32))
    assert observer.update(Q[::-1][::-1], ZERO, cfmpc.gravity_torque(model, Q)).shape == (7,)


def test_encoder_readings_lie_on_the_grid_and_the_filter_follows_a_ramp():
    settings = cfmpc.JointEncoderSettings()
    settings.resolution = 1e-3
    encoder = cfmpc.JointEncoder(2, settings)
    q = np.array([0.12345, -0.0016])
    np.testing.assert_array_equal(encoder.read(q), [0.123, -0.002])
    velocity = cfmpc.JointVelocityFilter(2)
    beta = 1.0 - np.exp(-2.0 * np.pi * 100.0 * 1e-3)
    assert velocity.gain == pytest.approx(beta, rel=1e-15)
    rate = np.array([0.8, -1.5])
    velocity.reset(np.zeros(2), np.zeros(2))
    for k in range(1, 50):
        v = velocity.update(rate * k * 1e-3)
        np.testing.assert_allclose(v, rate * (1.0 - (1.0 - beta) ** k), rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="q"):
        velocity.update(np.zeros(3))
    bad = cfmpc.JointVelocityFilterSettings()
    bad.cutoff_frequency = 600.0
    with pytest.raises(ValueError, match="cutoff_frequency"):
        cfmpc.JointVelocityFilter(7, bad)
