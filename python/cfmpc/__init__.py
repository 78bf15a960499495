"""cfmpc: contact-feedback model predictive control for torque-controlled robot arms.

The C++ library through pybind11 (the `_cfmpc` extension), with NumPy arrays in and out::

    import cfmpc
    model = cfmpc.load_urdf("models/lwr4plus.urdf")
    M = cfmpc.crba(model, q)
    run = cfmpc.run_scenario(cfmpc.load_scenario("examples/scenarios/obstacle.yaml", ["duration=0.5"]))
    run.summary.to_dict()["max_contact_force_N"]

A loop of one's own steps a plant (Simulator, or MujocoPlant where cfmpc is built with MuJoCo) and
may estimate the contacts from the arm's own sensors, as a robot would::

    estimator = cfmpc.ProprioceptiveContactEstimator(model, cfmpc.ProprioceptiveContactEstimatorSettings())
    step = plant.step(command.torque)
    feedback = estimator.update(step.time, step.q, step.v, step.joint_torque)  # [cfmpc.ContactFeedback]

Arguments take anything NumPy converts to float64 of the documented shape; a wrong shape, a NaN
where the kernel has no status to report it, or an argument the C++ library rejects raises
ValueError with the argument's name (the C++ message for std::invalid_argument).
"""

import json as _json

from ._cfmpc import *  # noqa: F401,F403  (the bound API, names as in the C++ one)
from ._cfmpc import PiecewiseTrajectory, ScenarioSummary

__all__ = [name for name in dir() if not name.startswith("_")]


def _summary_to_dict(self):
    """Every figure of summary.json as a dict (non-finite numbers as None)."""
    return _json.loads(self.to_json())


ScenarioSummary.to_dict = _summary_to_dict


def segment(kind="hold", start=0.0, end=0.0, **values):
    """A PiecewiseTrajectory.Segment from keywords: segment("line", 1.0, 9.0, from_=p0, to=p1)."""
    s = PiecewiseTrajectory.Segment()
    s.kind = getattr(PiecewiseTrajectory.Kind, kind.capitalize()) if isinstance(kind, str) else kind
    s.start, s.end = start, end
    for name, value in values.items():
        if not hasattr(s, name):
            raise ValueError(f"segment: unknown field '{name}'")
        setattr(s, name, value)
    return s


def hold(position, end=1e9, **values):
    """A trajectory that holds one end-effector position (and orientation, contact force) from t = 0."""
    return PiecewiseTrajectory([segment("hold", 0.0, end, from_=position, **values)])
