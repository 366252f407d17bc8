#!/usr/bin/env python3
"""Manual reliability check (issue 21, "What must show": 20 rounds of two writers per command,
0 mixed): not a ctest (it runs for minutes). From the repository root:

    tests/manual/two_writers_check.py --tool build/app/wedgeshift [--rounds 20] [--only fit]

For each command (simulate, optimise, fit, study, design) one reference run, then ROUNDS rounds
of two identical runs started together into one empty --out folder. A round is

  refused  one run exits 0, the other exits 1 saying another run is writing the folder;
  serial   both exit 0 (the second started after the first had finished: no overlap);
  BAD      anything else (both refused, a crash, a message that is not the lock's).

and the folder it leaves is then reduced as the golden check does (tests/golden/golden.py:
numbers only, timings left out) and compared with the reference's: any difference is MIXED.
Prints one line per command; exit 0 when no round was BAD or MIXED.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "golden"))
from golden import digests_of  # noqa: E402  (one canonical form of an output folder)

JOBS = {
    "simulate": ["simulate", "data/scenarios/a_shift_only_1_2.yaml"],
    "optimise": ["optimise", "data/optim/upshift_1_2_slope_a.yaml", "--solver", "nlopt:LN_COBYLA",
                 "--max-evaluations", "40", "--jobs", "1"],
    "fit": ["fit", "data/fits/bench_fit.yaml", "--threads", "1"],
    "study": ["study", "data/studies/plates_kt_1_2.yaml", "--jobs", "1"],
    "design": ["design", "tests/data/design/tiny_design.yaml", "--jobs", "1"],
}
LOCK_WORDS = ("another", "writing", "lock")


def clear(out):
    shutil.rmtree(out, ignore_errors=True)
    for side in (".designs.sqlite", ".evaluations.csv", ".results.sqlite"):
        if os.path.exists(out + side):
            os.remove(out + side)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", required=True)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    tool = os.path.abspath(a.tool)
    work = tempfile.mkdtemp(prefix="wedgeshift_two_writers_")
    failed = False
    for name, argv in JOBS.items():
        if a.only and name != a.only:
            continue
        # The reference is written to the rounds' own folder (outputs may name their folder).
        out = os.path.join(work, name)
        clear(out)
        r = subprocess.run([tool] + argv + ["--out", out], cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"{name}: reference run failed ({r.returncode}): {r.stderr.strip()[-300:]}")
            failed = True
            continue
        want = digests_of(out, "x")
        counts = {"refused": 0, "serial": 0, "BAD": 0, "MIXED": 0}
        for k in range(a.rounds):
            clear(out)
            procs = [subprocess.Popen([tool] + argv + ["--out", out], cwd=ROOT,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                     for _ in range(2)]
            res = [(p.wait(), p.stderr.read()) for p in procs]
            codes = sorted(c for c, _ in res)
            if codes == [0, 0]:
                counts["serial"] += 1
            elif codes == [0, 1] and any(w in e for c, e in res if c == 1 for w in LOCK_WORDS):
                counts["refused"] += 1
            else:
                counts["BAD"] += 1
                print(f"{name} round {k}: exit codes {codes}: "
                      + " | ".join(e.strip()[-200:] for _, e in res))
            got = digests_of(out, "x") if os.path.isdir(out) else {}
            if got != want:
                counts["MIXED"] += 1
                diff = sorted(set(got.items()) ^ set(want.items()))
                print(f"{name} round {k}: folder differs from the reference: {diff[:4]}")
            clear(out)
        failed |= counts["BAD"] > 0 or counts["MIXED"] > 0
        print(f"{name}: {a.rounds} rounds: {counts['refused']} one writer refused, "
              f"{counts['serial']} without overlap, {counts['BAD']} bad, {counts['MIXED']} mixed")
    shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
