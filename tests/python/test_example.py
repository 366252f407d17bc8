# examples/python_sweep.py runs as shipped (it is what the README tells notebook users to copy).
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
