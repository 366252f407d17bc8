# examples/python_sweep.py and python_optimise_fit.py run as shipped (it is what the README tells notebook users to copy).
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_example_runs(tmp_path):
    script = os.path.join(SOURCE_DIR, "examples", "python_sweep.py")
    p = subprocess.run([sys.executable, script], capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    assert p.stdout.count(" s: shift ") == 4
    assert "refused: powertrain.shift.phases[0].duration_s" in p.stdout


def test_optimise_fit_example_runs(tmp_path):
    script = os.path.join(SOURCE_DIR, "examples", "python_optimise_fit.py")
    p = subprocess.run([sys.executable, script, str(tmp_path / "out")], capture_output=True,
                       text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "optimise: " in p.stdout and "feasible True" in p.stdout, p.stdout
    assert "fit: " in p.stdout and "study: 8 evaluated, 0 failed" in p.stdout, p.stdout
    assert "refused: " in p.stdout and "no_such_fit.yaml" in p.stdout, p.stdout
    for f in ("optimise/summary.json", "fit/summary.json", "study/results.csv"):
        assert (tmp_path / "out" / f).exists(), f
