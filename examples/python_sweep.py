#!/usr/bin/env python3
"""Sweep one calibration parameter of the 1->2 shift from Python (or a notebook cell).

    PYTHONPATH=build/python /usr/bin/python3 examples/python_sweep.py

Loads the shift-only scenario, resolves one parameter once, sets it many times, and prints the
shift time and the jerk; with matplotlib installed it also plots the output torque of each run.
"""
import os
import sys

import wedgeshift as ws

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "data", "scenarios", "a_shift_only_1_2.yaml")

sc = ws.load(scenario, set=["solver.rtol=1e-6"])          # the same strings as --set
phase = sc.parameter("powertrain.shift.phases[0].duration_s")  # resolve once ...
print(f"{phase.path}: {phase.value} {phase.unit} in [{phase.min}, {phase.max}]")

runs = {}
for duration in (0.08, 0.09, 0.10, 0.12):
    phase.value = duration                                 # ... set many times (range-checked)
    r = sc.simulate()                                      # the GIL is free while it runs
    m = r.metrics                                          # dict, keys as in metrics.json
    print(f"  {duration:.2f} s: shift {m['shift.shift_time_s']:.4f} s, "
          f"jerk rms {m['shift.jerk_rms_m_s3']:.2f} m/s^3, {r.stats['steps']} steps")
    runs[duration] = r

try:
    sc.set("powertrain.shift.phases[0].duration_s", -1)    # errors are Python exceptions
except ws.InputError as e:                                 # (a ValueError), one line
    print("refused:", e)

try:
    import matplotlib
    if "ipykernel" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, ax = plt.subplots()
for duration, r in runs.items():
    t = r.trajectory["time_s"]                             # numpy arrays by column name
    ax.plot(t, r.trajectory["output_torque_Nm"], label=f"phase 1: {duration:.2f} s")
ax.set_xlabel("time [s]")
ax.set_ylabel("output torque [N·m]")
ax.legend()
fig.savefig("python_sweep.png", dpi=120)
print("wrote python_sweep.png")
