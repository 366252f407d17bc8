# Scenario -> simulate -> NumPy trajectory and metrics dict, the same numbers as the CLI.
import numpy as np
import pytest

import wedgeshift as ws
from conftest import SHIFT

PHASE = "powertrain.shift.phases[0].duration_s"


def test_trajectory_is_numpy_by_column():
    r = ws.load(SHIFT).simulate()
    assert r.ok and r.error == ""
    assert r.columns[0] == "time_s"
    assert list(r.trajectory.keys()) == list(r.columns)
    t = r.trajectory["time_s"]
    assert isinstance(t, np.ndarray) and t.dtype == np.float64
    assert all(len(v) == len(t) for v in r.trajectory.values())
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.2)  # a_shift_only_1_2 t_end_s
    assert np.all(np.diff(t) >= 0)  # event rows repeat a time
    assert r.stats["steps"] > 0 and r.events
    assert set(r.events[0]) == {"time_s", "actuator", "what", "value"}


def test_metrics_equal_the_cli(cli_metrics):
    r = ws.load(SHIFT).simulate()
    cli = cli_metrics(SHIFT)
    assert r.metrics["shift.completed"] == 1.0
    keys = [k for k in r.metrics if k != "wall_time_s"]
    assert keys and all(k in cli for k in keys)
    for k in keys:
        assert r.metrics[k] == cli[k], k  # metrics.json holds the shortest exact text


def test_overrides_are_the_set_strings(cli_metrics):
    sets = [PHASE + "=0.12"]
    r = ws.simulate(SHIFT, set=sets)
    assert r.metrics["shift.shift_time_s"] == cli_metrics(SHIFT, sets)["shift.shift_time_s"]
    assert r.metrics["shift.shift_time_s"] != ws.simulate(SHIFT).metrics["shift.shift_time_s"]
    as_dict = ws.simulate(SHIFT, set={PHASE: 0.12})
    assert as_dict.metrics == r.metrics | {"wall_time_s": as_dict.metrics["wall_time_s"]}


def test_metrics_only_run_has_the_same_metrics():
    full = ws.load(SHIFT).simulate()
    lean = ws.load(SHIFT).simulate(keep_rows=False)
    assert len(lean.trajectory["time_s"]) == 0
    assert lean.columns == full.columns
    for k, v in full.metrics.items():
        if k != "wall_time_s":
            assert lean.metrics[k] == v, k


def test_failed_run_returns_partial_result_or_raises():
    sc = ws.load(SHIFT, set=["solver.max_steps=100"])
    with pytest.raises(ws.SimulationError, match="solver.max_steps = 100"):
        sc.simulate()
    r = sc.simulate(check=False)
    assert not r.ok and "solver.max_steps = 100" in r.error
    assert 0 < len(r.trajectory["time_s"]) and r.trajectory["time_s"][-1] < 0.75
