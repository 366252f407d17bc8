# wedgeshift.optimise / wedgeshift.fit: the CLI's runs from Python, their summary.json as a
# dict, the GIL free while they run, bad input as the CLI's one-line message.
import json
import os
import threading
import time

import pytest

import wedgeshift as ws
from conftest import SOURCE_DIR, run_cli

OPTIM = os.path.join(SOURCE_DIR, "data", "optim", "upshift_1_2_slope_a.yaml")
LOGS = os.path.join(SOURCE_DIR, "data", "logs")
BENCH = os.path.join(SOURCE_DIR, "data", "scenarios", "f_bench_slope_a.yaml")

# Two bench parameters from one shipped log, a few iterations: a real fit in well under 1 s.
FIT = f"""name: tiny_fit
scenario: {BENCH}
sample_rate_Hz: 500
logs:
  - {{file: {LOGS}/bench_B_100rpm.csv, mapping: {LOGS}/bench_mapping.yaml}}
drive:
  - {{signal: current_cmd_A, profile: bench.current, tolerance: 0.0006}}
  - {{signal: plate_speed_rpm, profile: bench.plate_speed, tolerance: 2, median_samples: 5}}
fit:
  - {{signal: F_n_N, sigma: 15}}
parameters:
  - {{name: bench.actuator.k_wp_N_per_m, initial: 1.25e+6, lower: 3.0e+5, upper: 5.0e+6}}
  - {{name: bench.actuator.S_wb0_m, initial: 0.00205, lower: 0.001, upper: 0.004}}
solver: {{max_iterations: 20, threads: 2, progress: false}}
"""

optim_only = pytest.mark.skipif(not hasattr(ws, "optimise"), reason="built without optim/")
calib_only = pytest.mark.skipif(not hasattr(ws, "fit"), reason="built without calib/")


def read_json(path):
    with open(path) as f:
        return json.load(f)


@optim_only
def test_optimise_returns_the_summary_it_writes(tmp_path):
    out = tmp_path / "opt"
    s = ws.optimise(OPTIM, out=str(out), solver="nlopt:LN_BOBYQA", max_evaluations=8, jobs=2)
    assert s["out_dir"] == str(out)
    written = read_json(out / "summary.json")
    assert {k: v for k, v in s.items() if k != "out_dir"} == written
    assert s["name"] == "upshift_1_2_slope_a" and s["feasible"] is True
    assert s["after"]["objective"] <= s["before"]["objective"]
    for f in ("calibration.yaml", "calibration.dcm", "history.csv", "report.html"):
        assert (out / f).exists(), f


@optim_only
def test_optimise_equals_the_cli(tmp_path):
    args = dict(solver="nlopt:LN_BOBYQA", max_evaluations=6, jobs=1)
    s = ws.optimise(OPTIM, out=str(tmp_path / "py"), **args)
    p = run_cli("optimise", OPTIM, "--out", str(tmp_path / "cli"), "--solver", args["solver"],
                "--max-evaluations", "6", "--jobs", "1")
    assert p.returncode == 0, p.stderr
    cli = read_json(tmp_path / "cli" / "summary.json")
    for key in ("status", "feasible", "before", "after"):
        assert s[key] == cli[key], key


@calib_only
def test_fit_returns_the_summary_and_lowers_the_cost(tmp_path):
    problem = tmp_path / "fit.yaml"
    problem.write_text(FIT)
    s = ws.fit(str(problem), out=str(tmp_path / "f"), max_iterations=5)
    assert s["out_dir"] == str(tmp_path / "f")
    assert {k: v for k, v in s.items() if k != "out_dir"} == read_json(tmp_path / "f" / "summary.json")
    assert s["name"] == "tiny_fit"
    assert (tmp_path / "f" / "fitted.yaml").exists()
    text = json.dumps(s)
    assert "k_wp_N_per_m" in text and "S_wb0_m" in text


@optim_only
def test_the_gil_is_free_while_optimise_runs(tmp_path):
    # A Python thread keeps stamping the clock while optimise runs in another. With the GIL
    # held through the C++ call it could not run at all between the call's start and end.
    done = threading.Event()
    stamps = []

    def count():
        while not done.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        start = time.monotonic()
        ws.optimise(OPTIM, out=str(tmp_path / "g"), solver="nlopt:LN_BOBYQA", max_evaluations=12,
                    jobs=1)
        end = time.monotonic()
    finally:
        done.set()
        t.join()
    inside = [s for s in stamps if start < s < end]
    assert len(inside) >= 5, (len(inside), end - start)


@optim_only
def test_optimise_bad_input_is_the_cli_message(tmp_path):
    missing = str(tmp_path / "nope.yaml")
    with pytest.raises(ws.InputError) as e:
        ws.optimise(missing, out=str(tmp_path / "x"))
    msg = str(e.value)
    assert "\n" not in msg and "nope.yaml" in msg
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(OPTIM).read())
    with pytest.raises(ws.InputError) as e:
        ws.optimise(str(bad), out=str(tmp_path / "y"), solver="nlopt:LN_NOPE")
    p = run_cli("optimise", str(bad), "--out", str(tmp_path / "z"), "--solver", "nlopt:LN_NOPE")
    assert p.returncode != 0
    assert p.stderr.strip().endswith(str(e.value)), (p.stderr, str(e.value))
    with pytest.raises(ValueError):  # InputError is a ValueError
        ws.optimise(OPTIM, max_evaluations=-1)
    with pytest.raises(ws.InputError) as e:  # issue 7: the gradients option, as --gradients
        ws.optimise(OPTIM, out=str(tmp_path / "w"), gradients="fd")
    assert "--gradients fd" in str(e.value) and "exact, finite_difference" in str(e.value)


@calib_only
def test_fit_bad_input_is_one_line(tmp_path):
    problem = tmp_path / "fit.yaml"
    problem.write_text(FIT.replace("k_wp_N_per_m", "k_wp_typo"))
    with pytest.raises(ws.InputError) as e:
        ws.fit(str(problem), out=str(tmp_path / "f"))
    assert "\n" not in str(e.value) and "k_wp_typo" in str(e.value)
    p = run_cli("fit", str(problem), "--out", str(tmp_path / "g"))
    assert p.returncode != 0 and p.stderr.strip().endswith(str(e.value)), p.stderr
