# wedgeshift.study: the study command from Python; the same results.csv as the CLI, resumable.
import os

import pytest

import wedgeshift as ws
from conftest import SHIFT, run_cli

pytestmark = pytest.mark.skipif(not hasattr(ws, "study"), reason="built without studies/")

STUDY = f"""name: tiny
scenarios:
  - label: up12
    file: {SHIFT}
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    range: {{min: 8, max: 12}}
sampler: {{kind: lhs, points: 4, seed: 3}}
outputs: [shift.shift_time_s, shift.peak_current_A]
objectives:
  - {{output: up12.shift.shift_time_s, sense: min}}
"""


def results(folder):
    """results.csv without the per-point wall time column(s)."""
    with open(os.path.join(folder, "results.csv")) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    keep = [i for i, c in enumerate(header) if "wall" not in c]
    return [[row.split(",")[i] for i in keep] for row in lines]


def test_study_summary_and_results_equal_the_cli(tmp_path):
    study = tmp_path / "tiny.yaml"
    study.write_text(STUDY)
    s = ws.study(str(study), str(tmp_path / "py"), jobs=2)
    assert s["name"] == "tiny" and s["total"] == 4 and s["evaluated"] == 4
    assert s["failed"] == 0 and s["done_before"] == 0
    for f in ("results.sqlite", "results.csv", "report.html"):
        assert os.path.exists(tmp_path / "py" / f), f
    p = run_cli("study", str(study), "--out", str(tmp_path / "cli"), "--jobs", "1")
    assert p.returncode == 0, p.stderr
    assert results(tmp_path / "py") == results(tmp_path / "cli")
    again = ws.study(str(study), str(tmp_path / "py"))  # resumes: nothing left to do
    assert again["done_before"] == 4 and again["evaluated"] == 0


def test_bad_study_file_raises_input_error(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(STUDY.replace("kind: lhs", "kind: lhz"))
    with pytest.raises(ws.InputError, match="lhz"):
        ws.study(str(study), str(tmp_path / "out"))
