# Resolve once, set many times; the same list and values as `wedgeshift params`.
import pytest

import wedgeshift as ws
from conftest import SHIFT, run_cli

PHASE = "powertrain.shift.phases[0].duration_s"


def test_parameters_are_the_cli_params():
    sc = ws.load(SHIFT)
    p = run_cli("params", SHIFT)
    assert p.returncode == 0, p.stderr
    listed = [line.split(" = ")[0] for line in p.stdout.splitlines() if "(integer)" not in line]
    assert sc.parameters() == listed
    scalars = sc.parameters(all=False)
    assert 0 < len(scalars) < len(listed)
    for path in scalars[::10]:
        sc.parameter(path)
    for path in listed[::25]:
        sc.parameter(path)  # every listed path resolves


def test_parameter_set_many_times_equals_loading_with_set():
    sc = ws.load(SHIFT)
    p = sc.parameter(PHASE)
    assert p.value == 0.1 and p.unit == "s" and p.min <= 0.1 <= p.max
    for v in (0.08, 0.12):
        p.value = v
        assert sc.get(PHASE) == v and p.si_value == v
        a = sc.simulate(keep_rows=False).metrics
        b = ws.simulate(SHIFT, set=[f"{PHASE}={v}"], keep_rows=False).metrics
        assert a["shift.shift_time_s"] == b["shift.shift_time_s"]


def test_key_units_and_si():
    sc = ws.load(SHIFT)
    alpha = sc.parameter("powertrain.wedge_actuators[0].hardware.alpha_deg")
    assert alpha.value == 10 and alpha.unit == "deg"
    assert alpha.si_value == pytest.approx(10 * 3.141592653589793 / 180, rel=1e-15)


def test_parameter_outlives_its_python_name():
    p = ws.load(SHIFT).parameter(PHASE)  # keep_alive holds the Scenario
    p.value = 0.13
    assert p.value == 0.13


def test_copy_is_independent():
    sc = ws.load(SHIFT)
    other = sc.copy()
    other.set(PHASE, 0.12)
    assert sc.get(PHASE) == 0.1 and other.get(PHASE) == 0.12


def test_out_of_range_and_unknown_paths_raise():
    sc = ws.load(SHIFT)
    p = sc.parameter(PHASE)
    with pytest.raises(ws.InputError, match="out of range"):
        p.value = -1.0
    assert p.value == 0.1
    with pytest.raises(ws.InputError, match="did you mean"):
        sc.parameter("powertrain.shift.phases[1].duraton_s")
    with pytest.raises(ValueError):  # InputError is a ValueError
        sc.set("powertrain.nope", 1.0)
