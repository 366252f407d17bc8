#!/usr/bin/env python3
"""Issue 20 §4's gradient audit: exact gradients of every shift metric against central
differences at random points of an optimiser problem's box.

    docs/scripts/gradient_audit.py --tool build/app/wedgeshift data/optim/upshift_1_2_slope_a.yaml \
        [--points 20] [--seed 1] [--fd-steps 1e-4,1e-6] [--csv runs/gradient_audit.csv]

For each of POINTS uniform random points of the problem's variable box (seeded), one
`wedgeshift gradient` run of the problem's scenario with the point's values `--set`, every
numeric shift metric of the scenario, every variable, at solver.rtol 1e-10 / atol 1e-12 (--rtol), with
central differences at the relative steps of --fd-steps (default 1e-4 and 1e-6; the issue's
"several steps": e.g. 1e-3,1e-4,1e-5,1e-6). Each (metric, variable) entry is classed as
  agree        exact within 1e-4 (relative) of the difference at one of the steps, or both
               negligible (|∂m/∂p| × the variable's range below 1e-8 of the metric's scale);
  flagged      the gradient command reports the metric not differentiable there;
  fd_unstable  no two of the differences agree with each other within 1e-3 (an event moves
               across the step, a kink, or the solver's noise over a small step: the
               difference is not a derivative there);
  disagree     anything else: a wrong exact gradient, or a metric that should be flagged.
With --explain, every fd_unstable and disagree entry is re-run by `simulate` at the point
moved by ± each step in its variable, and counted as
  event_order  when the sequence of events (actuator, what) of one of those runs differs from
               the point's own: the difference spans a change of the event sequence, where
               the metric is not one smooth function (issue 20 §4's "explained by an
               event-order change");
what is left in fd_unstable and disagree is not explained that way.
Prints the counts and every `disagree` entry; writes every entry to --csv. Exit 0.
"""
import argparse
import csv
import json
import os
import random
import subprocess
import sys

import yaml

SKIP = {"shift.completed", "shift.command_time_s", "shift.window_end_s", "shift.oncoming_slope_W"}


def leaves(prefix, node):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(f"{prefix}.{k}", v)
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield prefix


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("problem")
    ap.add_argument("--tool", required=True)
    ap.add_argument("--points", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--csv", default="")
    ap.add_argument("--fd-steps", default="1e-4,1e-6", help="relative steps, comma-separated")
    ap.add_argument("--rtol", type=float, default=1e-10, help="solver.rtol of every run (atol 1e-2 of it)")
    ap.add_argument("--explain", action="store_true",
                    help="re-run the fd_unstable and disagree entries' difference points and class "
                         "those whose event sequence changes as event_order")
    a = ap.parse_args()
    with open(a.problem) as f:
        prob = yaml.safe_load(f)
    scenario = os.path.join(os.path.dirname(a.problem), prob["scenario"])
    vars_ = [(v["parameter"], float(v["lower"]), float(v["upper"])) for v in prob["variables"]]
    tight = ["--set", f"solver.rtol={a.rtol!r}", "--set", f"solver.atol={a.rtol * 1e-2!r}"]
    steps = [float(v) for v in a.fd_steps.split(",")]
    rng = random.Random(a.seed)
    counts = {"agree": 0, "flagged": 0, "event_order": 0, "fd_unstable": 0, "disagree": 0}
    event_cache = {}

    def events_at(sets):
        key = tuple(sets)
        if key not in event_cache:
            out = "/tmp/gradient_audit_explain"
            r = subprocess.run([a.tool, "simulate", scenario, "--out", out] + tight + sets,
                               capture_output=True, text=True)
            if r.returncode != 0:
                event_cache[key] = ("failed",)
            else:
                with open(os.path.join(out, "metrics.json")) as f:
                    ev = json.load(f).get("events", [])
                event_cache[key] = tuple((e["actuator"], e["what"]) for e in ev)
        return event_cache[key]

    def event_order_changes(x, j):
        base = [s_ for (n, _, _), v in zip(vars_, x) for s_ in ("--set", f"{n}={v!r}")]
        ref = events_at(base)
        for h in steps:
            for sign in (+1.0, -1.0):
                xs = list(x)
                xs[j] = x[j] + sign * (h * abs(x[j]) if x[j] != 0 else h)
                moved = [s_ for (n, _, _), v in zip(vars_, xs) for s_ in ("--set", f"{n}={v!r}")]
                if events_at(moved) != ref:
                    return True
        return False
    rows, bad, skipped = [], [], 0
    metrics = None
    for k in range(a.points):
        x = [lo + rng.random() * (hi - lo) for _, lo, hi in vars_]
        sets = []
        for (name, _, _), v in zip(vars_, x):
            sets += ["--set", f"{name}={v!r}"]
        if metrics is None:
            out = "/tmp/gradient_audit_probe"
            subprocess.run([a.tool, "simulate", scenario, "--out", out] + tight + sets,
                           check=True, capture_output=True, text=True)
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            metrics = [p for p in leaves("shift", m.get("shift", {})) if p not in SKIP]
        cmd = [a.tool, "gradient", scenario, "--wrt", ",".join(n for n, _, _ in vars_),
               "--metrics", ",".join(metrics), "--fd-steps", a.fd_steps, "--json"] + tight + sets
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"point {k}: gradient failed ({r.stderr.strip().splitlines()[-1:]}); skipped")
            skipped += 1
            continue
        g = json.loads(r.stdout)
        for m in g["metrics"]:
            scale = max(abs(m.get("value", 0.0)), 1e-6)
            for name, lo, hi in vars_:
                if not m.get("differentiable", False):
                    cls, ex, fd = "flagged", None, [None] * len(steps)
                else:
                    ex = m["gradient"][name]
                    by_step = {d["relative_step"]: d["gradient"][name]
                               for d in m.get("finite_differences", [])}
                    fd = [by_step[min(by_step, key=lambda r: abs(r / h - 1))] for h in steps]
                    neg = lambda v: abs(v) * (hi - lo) <= 1e-8 * scale
                    def close(u, v, tol):
                        return abs(u - v) <= tol * max(abs(u), abs(v)) or (neg(u) and neg(v))
                    if any(close(ex, f, 1e-4) for f in fd):
                        cls = "agree"
                    elif not any(close(fd[i], fd[j], 1e-3)
                                 for i in range(len(fd)) for j in range(i + 1, len(fd))):
                        cls = "fd_unstable"
                    else:
                        cls = "disagree"
                    if cls in ("fd_unstable", "disagree") and a.explain:
                        j = [n for n, _, _ in vars_].index(name)
                        if event_order_changes(x, j):
                            cls = "event_order"
                    if cls == "disagree":
                        bad.append((k, m["name"], name, ex, fd))
                counts[cls] += 1
                rows.append([k, m["name"], name, cls, ex] + fd + [m.get("note", "")])
    total = sum(counts.values())
    print(f"{a.problem}: {a.points - skipped} points x {len(metrics or [])} metrics x "
          f"{len(vars_)} variables = {total} entries")
    for c, n in counts.items():
        print(f"  {c:12s} {n:6d}  {100.0 * n / max(total, 1):6.2f} %")
    for k, mn, vn, ex, fd in bad:
        print(f"  disagree: point {k} {mn} d/d {vn}: exact {ex:.6g}, " +
              ", ".join(f"FD {h:g} {f:.6g}" for h, f in zip(steps, fd)))
    if a.csv:
        os.makedirs(os.path.dirname(a.csv) or ".", exist_ok=True)
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["point", "metric", "variable", "class", "exact"] +
                       [f"fd_{h:g}" for h in steps] + ["note"])
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
