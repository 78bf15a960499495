"""Shared fixtures: the repository's LWR model, and the C++ reference program's figures."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import cfmpc

SOURCE_DIR = pathlib.Path(os.environ.get("CFMPC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
MODEL_PATH = SOURCE_DIR / "models" / "lwr4plus.urdf"


@pytest.fixture(scope="session")
def model_path():
    return str(MODEL_PATH)


@pytest.fixture(scope="session")
def model():
    return cfmpc.load_urdf(str(MODEL_PATH))


def _reference_program():
    program = os.environ.get("CFMPC_CPP_REFERENCE")
    if not program:
        program = SOURCE_DIR / "build" / "python" / "cfmpc_python_reference"
    if not pathlib.Path(program).exists():
        pytest.skip(f"the C++ reference program {program} is not built")
    return str(program)


def _run_reference(*args):
    out = subprocess.run([_reference_program(), str(MODEL_PATH), *map(str, args)], check=True, capture_output=True,
                         text=True)
    return json.loads(out.stdout)


@pytest.fixture(scope="session")
def cpp_reference():
    """The figures of cfmpc_python_reference (python/tests/cpp_reference.cpp) at reference_inputs.py's inputs."""
    figures = _run_reference("--updates", 3)
    return {key: np.asarray(value) if isinstance(value, list) else value for key, value in figures.items()}


@pytest.fixture(scope="session")
def cpp_estimation_reference():
    """cfmpc_python_reference --estimation: the estimator on the Simulator's readings, link 3 on the box."""
    return _run_reference("--estimation")


@pytest.fixture(scope="session")
def cpp_mujoco_reference():
    """cfmpc_python_reference --mujoco: the MuJoCo plant's steps under a fixed command."""
    from reference_inputs import MUJOCO_STEPS

    if not hasattr(cfmpc, "MujocoPlant"):
        pytest.skip("cfmpc was built without the MuJoCo plant")
    return _run_reference("--mujoco", MODEL_PATH, MUJOCO_STEPS)
