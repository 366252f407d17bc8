#!/usr/bin/env python3
"""Optimise a shift calibration, fit bench parameters and run a small trade study from Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_optimise_fit.py [OUT]

Each call runs what the command of the same name runs (same output folder: summary.json,
report.html, ...) with the GIL released, and returns the summary as a dict. Short budgets here
so it finishes in seconds; drop them for the real runs.
"""
import os
import sys

import wedgeshift as ws

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "data")
out = sys.argv[1] if len(sys.argv) > 1 else "runs/python_example"

# 1. The 1->2 calibration (`wedgeshift optimise`): 30 simulations with BOBYQA.
o = ws.optimise(os.path.join(data, "optim", "upshift_1_2_slope_a.yaml"),
                out=os.path.join(out, "optimise"), solver="nlopt:LN_BOBYQA",
                max_evaluations=30, fresh=True)
print(f"optimise: {o['status']}, feasible {o['feasible']}, objective "
      f"{o['before']['objective']:.4g} -> {o['after']['objective']:.4g}")
for name, value in o["after"]["variables"].items():
    print(f"  {name} = {value:.6g}")

# 2. The bench fit (`wedgeshift fit`), capped at 3 iterations.
f = ws.fit(os.path.join(data, "fits", "bench_fit.yaml"), out=os.path.join(out, "fit"),
           max_iterations=3)
print(f"fit: {f['status']} after {f['iterations']} iterations, cost "
      f"{f['cost_initial']:.4g} -> {f['cost_final']:.4g}")
for p in f["parameters"][:4]:
    print(f"  {p['label']} = {p['value']:.6g} {p['unit']} (sigma {p['sigma']})")

# 3. A study (`wedgeshift study`): 8 Latin-hypercube points of the wedge angle on the 1->2
#    shift (the shipped data/studies/*.yaml are the real ones). A rerun on the same folder
#    resumes what it holds, so a notebook can run a long study in pieces.
os.makedirs(out, exist_ok=True)
study = os.path.join(out, "alpha_study.yaml")
with open(study, "w") as fh:
    fh.write(f"""name: alpha_example
scenarios:
  - {{label: up12, file: {os.path.abspath(os.path.join(data, "scenarios", "a_shift_only_1_2.yaml"))}}}
variables:
  - name: alpha_deg
    path: powertrain.wedge_actuators[0].hardware.alpha_deg
    range: {{min: 8, max: 12}}
sampler: {{kind: lhs, points: 8, seed: 1}}
outputs: [shift.shift_time_s, shift.peak_current_A]
objectives:
  - {{output: up12.shift.shift_time_s, sense: min}}
""")
s = ws.study(study, os.path.join(out, "study"), jobs=2, restart=True)
print(f"study: {s['evaluated']} evaluated, {s['failed']} failed, {s['wall_s']:.2f} s")

try:
    ws.fit(os.path.join(data, "fits", "no_such_fit.yaml"))
except ws.InputError as e:          # bad input: one line, as the CLI prints it
    print("refused:", e)
