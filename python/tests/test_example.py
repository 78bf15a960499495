"""examples/python/run_scenario.py on a short obstacle run: it writes both plots and the summary."""

import importlib.util
import json

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("matplotlib")


def test_run_scenario_example_writes_its_plots(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("run_scenario", SOURCE_DIR / "examples" / "python" / "run_scenario.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    status = example.main([str(SOURCE_DIR / "examples" / "scenarios" / "obstacle.yaml"), "--set", "duration=0.2",
                           "--set", "disturbance.enabled=false", "--out", str(tmp_path)])
    assert status == 0
    assert (tmp_path / "contact_force.png").stat().st_size > 0
    assert (tmp_path / "end_effector.png").stat().st_size > 0
    printed = capsys.readouterr().out
    summary = json.loads(printed[: printed.rindex("}") + 1])
    assert summary["updates"] == 200
