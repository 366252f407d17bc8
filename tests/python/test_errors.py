# Errors arrive as Python exceptions carrying the CLI's one-line message.
import os

import pytest

import wedgeshift as ws
from conftest import SHIFT, SOURCE_DIR, run_cli


def cli_error(*args):
    p = run_cli(*args)
    assert p.returncode != 0
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("wedgeshift: error: ")
    return line[len("wedgeshift: error: "):]


@pytest.mark.parametrize("assignment", [
    "powertrain.shift.phases[1].duraton_s=0.1",   # unknown key
    "powertrain.shift.phases[0].duration_s=abc",  # not a number
    "powertrain.shift.phases[0].duration_s=-1",   # out of range
    "no_equals_sign",
])
def test_bad_override_same_message_as_cli(assignment, tmp_path):
    expected = cli_error("simulate", SHIFT, "--set", assignment, "--out", str(tmp_path / "r"))
    with pytest.raises(ws.InputError) as e:
        ws.load(SHIFT, set=[assignment])
    assert str(e.value) == expected
    assert "\n" not in str(e.value)


def test_inconsistent_scenario_same_message_as_cli(tmp_path):
    sets = ["powertrain.shift.command_time_s=1.3"]  # after t_end_s (1.2 s)
    expected = cli_error("simulate", SHIFT, "--set", sets[0], "--out", str(tmp_path / "r"))
    with pytest.raises(ws.InputError) as e:
        ws.simulate(SHIFT, set=sets)
    assert str(e.value) == expected


def test_missing_file_names_it():
    missing = os.path.join(SOURCE_DIR, "data", "scenarios", "nope.yaml")
    with pytest.raises(ws.InputError, match="nope.yaml"):
        ws.load(missing)


def test_one_string_is_not_a_list():
    with pytest.raises(ws.InputError, match="list of 'path=value'"):
        ws.load(SHIFT, set="solver.rtol=1e-6")
