#!/usr/bin/env python3
"""Golden check: the shipped jobs' outputs, number for number, against stored digests.

Runs `paper`, `optimise` (every shipped problem), `fit` (both shipped problems), `study` (two
shipped studies) and `design` (a small problem) into OUT, then reduces every CSV, JSON, YAML
and DCM file of their output folders to a canonical text (timings, host and path-dependent
fields left out: see VOLATILE) and compares its SHA-256 with tests/data/golden/digests.json.
A refactor must leave every digest as it was; a physics change that moves numbers updates them
with --update, and its commit says why.

    tests/golden/golden.py --tool build/app/wedgeshift [--out build/golden] [--update] [--only optimise]
"""
import argparse
import csv
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DIGESTS = os.path.join(ROOT, "tests", "data", "golden", "digests.json")
# Fields that differ from run to run without any number of the model moving.
VOLATILE = re.compile(r"(wall|cpu|elapsed|seconds_per|rate|eta|_time_s$|^time_per|timestamp|"
                      r"date|host|jobs$|threads$|ranks$|^started|^finished|duration_s$)",
                      re.I)

JOBS = [
    ("paper", ["paper", "--out", "{out}"]),
    ("optimise/upshift_1_2_slope_a", ["optimise", "data/optim/upshift_1_2_slope_a.yaml", "--out", "{out}", "--jobs", "2"]),
    ("optimise/upshift_1_2_15pct", ["optimise", "data/optim/upshift_1_2_15pct.yaml", "--out", "{out}", "--jobs", "2"]),
    ("optimise/upshift_1_2_30pct", ["optimise", "data/optim/upshift_1_2_30pct.yaml", "--out", "{out}", "--jobs", "2"]),
    ("optimise/upshift_5_6", ["optimise", "data/optim/upshift_5_6.yaml", "--out", "{out}", "--jobs", "2"]),
    ("optimise/downshift_2_1_power_off", ["optimise", "data/optim/downshift_2_1_power_off.yaml", "--out", "{out}", "--jobs", "2"]),
    ("fit/bench_fit", ["fit", "data/fits/bench_fit.yaml", "--out", "{out}"]),
    ("fit/dyno_fit", ["fit", "data/fits/dyno_fit.yaml", "--out", "{out}"]),
    ("study/plates_kt_1_2", ["study", "data/studies/plates_kt_1_2.yaml", "--out", "{out}"]),
    ("study/morris_screening_1_2", ["study", "data/studies/morris_screening_1_2.yaml", "--out", "{out}"]),
    ("design/tiny_design", ["design", "tests/data/design/tiny_design.yaml", "--out", "{out}"]),
]


def canonical_json(v):
    if isinstance(v, dict):
        return {k: canonical_json(x) for k, x in sorted(v.items()) if not VOLATILE.search(k)}
    if isinstance(v, list):
        return [canonical_json(x) for x in v]
    return v


def canonical(path):
    name = os.path.basename(path)
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    if name.endswith(".json"):
        return json.dumps(canonical_json(json.loads(text)), sort_keys=True)
    if name.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(text)))
        if not rows:
            return ""
        keep = [i for i, h in enumerate(rows[0]) if not VOLATILE.search(h)]
        return "\n".join(",".join(r[i] for i in keep if i < len(r)) for r in rows)
    # YAML, DCM: lines that carry a timing or a date left out.
    return "\n".join(l for l in text.splitlines() if not VOLATILE.search(l.split(":")[0]))


def digests_of(folder, prefix):
    out = {}
    for dirpath, _, files in os.walk(folder):
        for f in sorted(files):
            if not f.endswith((".csv", ".json", ".yaml", ".dcm")):
                continue
            p = os.path.join(dirpath, f)
            key = prefix + "/" + os.path.relpath(p, folder)
            out[key] = hashlib.sha256(canonical(p).encode()).hexdigest()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", required=True, help="the wedgeshift executable")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "golden"))
    ap.add_argument("--update", action="store_true", help="store the digests of this run")
    ap.add_argument("--only", default="", help="run only the jobs whose name starts with this")
    a = ap.parse_args()
    tool = os.path.abspath(a.tool)
    got = {}
    for name, argv in JOBS:
        if a.only and not name.startswith(a.only):
            continue
        # A relative output folder under the repository, the same in every checkout, so that
        # paths written into the outputs agree.
        out = os.path.relpath(os.path.join(a.out, name), ROOT)
        shutil.rmtree(os.path.join(ROOT, out), ignore_errors=True)
        # The stores beside the folder: design's designs.sqlite, optimise's evaluation cache.
        for store in (out + ".designs.sqlite", out + ".evaluations.csv"):
            if os.path.exists(os.path.join(ROOT, store)):
                os.remove(os.path.join(ROOT, store))
        cmd = [tool] + [x.format(out=out) for x in argv]
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        if r.returncode not in (0, 2):
            print(f"golden: {name}: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr[-2000:]}")
            return 1
        got.update(digests_of(os.path.join(ROOT, out), name))
        print(f"golden: {name}: {sum(1 for k in got if k.startswith(name + '/'))} files")
    if a.update:
        stored = {}
        if a.only and os.path.exists(DIGESTS):
            with open(DIGESTS) as f:
                stored = {k: v for k, v in json.load(f).items() if not k.startswith(a.only)}
        stored.update(got)
        os.makedirs(os.path.dirname(DIGESTS), exist_ok=True)
        with open(DIGESTS, "w") as f:
            json.dump(stored, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"golden: {len(got)} digests stored in {os.path.relpath(DIGESTS, ROOT)}")
        return 0
    with open(DIGESTS) as f:
        want = json.load(f)
    if a.only:
        want = {k: v for k, v in want.items() if k.startswith(a.only)}
    bad = sorted(k for k in set(want) | set(got) if want.get(k) != got.get(k))
    for k in bad:
        state = "missing" if k not in got else ("new" if k not in want else "differs")
        print(f"golden: {k}: {state}")
    print(f"golden: {len(got) - len([k for k in bad if k in got])} of {len(want)} outputs identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
