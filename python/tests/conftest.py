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


@pytest.fixture(scope="session")
def cpp_reference():
    """The figures of cfmpc_python_reference (python/tests/cpp_reference.cpp) at reference_inputs.py's inputs."""
    program = os.environ.get("CFMPC_CPP_REFERENCE")
    if not program:
        program = SOURCE_DIR / "build" / "python" / "cfmpc_python_reference"
    if not pathlib.Path(program).exists():
        pytest.skip(f"the C++ reference program {program} is not built")
    out = subprocess.run([str(program), str(MODEL_PATH), "--updates", "3"], check=True, capture_output=True, text=True)
    figures = json.loads(out.stdout)
    return {key: np.asarray(value) if isinstance(value, list) else value for key, value in figures.items()}
