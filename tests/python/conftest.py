# Shared fixtures of the Python module tests (run by ctest: python.pytest, with PYTHONPATH at
# the built module and WEDGESHIFT_SOURCE_DIR / WEDGESHIFT_CLI set).
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.path.abspath(os.environ.get("WEDGESHIFT_SOURCE_DIR",
                                            os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.path.abspath(os.environ.get("WEDGESHIFT_CLI", "wedgeshift"))
SHIFT = os.path.join(SOURCE_DIR, "data", "scenarios", "a_shift_only_1_2.yaml")


def flatten(tree, prefix=""):
    """metrics.json nests on the dots of the metric keys; the module's dict is flat."""
    out = {}
    for k, v in tree.items():
        key = prefix + "." + k if prefix else k
        if isinstance(v, dict):
            out.update(flatten(v, key))
        else:
            out[key] = v
    return out


def run_cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


@pytest.fixture
def cli_metrics(tmp_path):
    """metrics of `wedgeshift simulate SCENARIO --set ...`, flattened."""
    def run(scenario, sets=()):
        out = tmp_path / "run"
        args = ["simulate", scenario, "--out", str(out)]
        for s in sets:
            args += ["--set", s]
        p = run_cli(*args)
        assert p.returncode == 0, p.stderr
        with open(out / "metrics.json") as f:
            return flatten(json.load(f))
    return run
