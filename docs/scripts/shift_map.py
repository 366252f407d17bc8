#!/usr/bin/env python3
"""The 6T40 shift map as a chain of runs: launch from rest in 1st at 30 %, 1->2 ... 5->6, then
the driver lifts off and the car coasts down 6->5 ... 2->1 (power-off), every shift with its
calibration from the issue-26 batch.

    python3 docs/scripts/shift_map.py [--calibrations DIR] [--out runs/shift_map] [--check]

A scenario holds one shift, and the clutches it does not actuate are rigid for the whole run
(data/layouts/README.md, "A sequence of shifts"), so the map is a chain of segments, each a
scenario written here and run with `wedgeshift simulate`, each starting from the previous one's
last row:

  cruise in gear g (no shift) until the input speed reaches the next shift's point (the plan's
  shift point, data/layouts/all_shifts_plan.yaml) or --max-cruise-s -> the shift's segment
  (the generated scenario data/scenarios/all_shifts/ID.yaml with the calibration of ID) -> ...

A segment takes the generated scenario of its shift for the layout (which clutch is rigid,
which wedge is held, which is on-coming), and from the previous segment the engine and vehicle
speeds, the shaft torque and the held wedge's rotation, rate and current. Where the rigid
clutch changes between two shifts (C1234 rigid up to 4th, off-going in the 4->5; C456 rigid in
the 5->4, off-going in the 4->3) the newly actuated wedge starts from its settled hold in the
generated scenario (the gear is locked either way).

--calibrations DIR takes DIR/<ID>/calibration.yaml (the output of `wedgeshift optimise
data/optim/all_shifts.yaml --out DIR`); without it the starting calibrations of
data/shifts/all_shifts/. Writes OUT/NN_<segment>/ (run folders), OUT/whole/ (the segments
joined on one time axis: trajectory.csv with every column of any segment, blank-free: a column a
segment lacks is 0 there; metrics.json with each shift's metrics), OUT/report.html
(`wedgeshift report` over the shift segments) and OUT/summary.json. --check: exit 1 unless
every shift locks in time and its new gear holds.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys

import yaml

from wedgeshift_cli import ROOT, Tool


def read_rows(run_dir):
    with open(os.path.join(run_dir, "trajectory.csv")) as f:
        r = csv.reader(f)
        head = next(r)
        return head, [[float(v) for v in row] for row in r]


def metrics(run_dir):
    with open(os.path.join(run_dir, "metrics.json")) as f:
        return json.load(f)


class ShiftMap:
    def __init__(a, args):
        a.tool = Tool(os.path.abspath(args.tool), "shift_map")
        a.out = os.path.abspath(args.out)
        a.cal_dir = os.path.abspath(args.calibrations) if args.calibrations else None
        if args.optimise:
            a.cal_dir = a.optimise_map_problems(args.max_evaluations, args.throttle_pct)
        a.max_cruise = args.max_cruise_s
        a.plan = yaml.safe_load(open(os.path.join(ROOT, "data/layouts/all_shifts_plan.yaml")))
        a.throttle = args.throttle_pct
        a.segments = []  # (name, run_dir, kind, id or None, t0)
        a.t = 0.0
        a.state = None   # previous segment's last row as {column: value}

    def map_ids(self, throttle):
        """The problems of the map's ten shifts, in the order the map runs them."""
        gears = ["1", "2", "3", "4", "5", "6"]
        return ([f"upshift_{gears[k]}_{gears[k + 1]}_{throttle:g}pct" for k in range(5)] +
                [f"downshift_{gears[k]}_{gears[k - 1]}_power_off" for k in range(5, 0, -1)])

    def optimise_map_problems(self, budget, throttle):
        """Optimise the map's ten problems (data/optim/all_shifts/, the default solver and
        budget, or at most `budget` simulations each) into OUT/optimised/ and return that
        folder: the map
        then runs optimised calibrations, each tuned at its own settled start, from the states
        the chain hands it. Exit code 2 (a problem without a feasible point) is the map's to
        judge: it runs what the optimiser returned."""
        d = os.path.join(self.out, "optimised")
        os.makedirs(self.out, exist_ok=True)
        batch = os.path.join(self.out, "optimise_map.yaml")
        with open(batch, "w") as f:
            f.write("# Written by docs/scripts/shift_map.py --optimise: the shift map's ten problems.\n"
                    "name: shift_map_problems\nproblems:\n" +
                    "".join(f"  - {{file: {os.path.join(ROOT, 'data/optim/all_shifts', cid + '.yaml')}}}\n"
                            for cid in self.map_ids(throttle)))
        self.tool.run("optimise", batch, "--out", d, "--fresh",
                      *(["--max-evaluations", str(budget)] if budget else []),
                      tolerate=lambda code, err: code == 2)
        return d

    def scenario(self, cid):
        path = os.path.join(ROOT, "data/scenarios/all_shifts", cid + ".yaml")
        return yaml.safe_load(open(path)), path

    def calibration_path(self, cid):
        if self.cal_dir:
            p = os.path.join(self.cal_dir, cid, "calibration.yaml")
            if not os.path.isfile(p):
                sys.exit(f"shift_map: --calibrations {self.cal_dir}: no {cid}/calibration.yaml")
            return p
        return os.path.join(ROOT, "data/shifts/all_shifts", cid + ".yaml")

    def write_segment(self, name, cid, sc, t_end, shift, throttle):
        """A scenario file for the segment: the generated scenario of `cid`, its state replaced
        by the previous segment's last row (absolute paths: it lives in OUT/)."""
        base = os.path.join(ROOT, "data/scenarios/all_shifts")
        pt = sc["powertrain"]
        for k in ("engine", "converter", "gearbox", "vehicle"):
            pt[k] = os.path.normpath(os.path.join(base, pt[k]))
        for w in pt["wedge_actuators"]:
            w["hardware"] = os.path.normpath(os.path.join(base, w["hardware"]))
        if shift:
            pt["shift"] = shift
        else:
            pt.pop("shift", None)
        pt["throttle"] = throttle
        s = self.state
        if s is not None:
            pt["engine_speed0_rpm"] = s["engine_speed_rpm"]
            pt["vehicle_speed0_kmh"] = s["vehicle_speed_kmh"]
            pt["output_torque0_Nm"] = s["output_torque_Nm"]
            for w in pt["wedge_actuators"]:
                c = w["clutch"]
                if c + "_theta_wb_rad" in s and c in pt["held"]:
                    # The wedge that holds the gear, where the previous segment left it.
                    w["theta_wb0_rad"] = s[c + "_theta_wb_rad"]
                    w["theta_wb_dot0_rad_s"] = s[c + "_theta_wb_dot_rad_s"]
                    w["current"] = s[c + "_current_A"]
        sc["name"] = name
        sc["t_end_s"] = t_end
        sc["sample_rate_Hz"] = 200
        d = os.path.join(self.out, f"{len(self.segments):02d}_{name}")
        os.makedirs(self.out, exist_ok=True)
        path = d + ".yaml"
        with open(path, "w") as f:
            yaml.safe_dump(sc, f, sort_keys=False)
        return path, d

    def simulate(self, path, d):
        shutil.rmtree(d, ignore_errors=True)
        self.tool.run("simulate", path, "--out", d)
        head, rows = read_rows(d)
        return head, rows

    def cruise(self, gear, next_id, until_rpm, rising, throttle):
        """Gear `gear` without a shift until the input speed crosses until_rpm (or max)."""
        sc, _ = self.scenario(next_id)
        name = f"cruise_{gear}_{throttle:g}pct"
        path, d = self.write_segment(name, next_id, sc, self.max_cruise, None, throttle)
        head, rows = self.simulate(path, d)
        i_in = head.index("input_speed_rpm")
        hit = next((k for k, r in enumerate(rows)
                    if (r[i_in] >= until_rpm if rising else r[i_in] <= until_rpm)), None)
        if hit is not None and hit > 0:  # rerun to the crossing, so the last row is the state
            t_end = max(rows[hit][0], 0.01)
            sc, _ = self.scenario(next_id)
            path, d = self.write_segment(name, next_id, sc, t_end, None, throttle)
            head, rows = self.simulate(path, d)
        self.finish(name, d, "cruise", None, head, rows)

    def shift(self, cid, throttle):
        sc, _ = self.scenario(cid)
        name = cid
        path, d = self.write_segment(name, cid, sc, sc["t_end_s"], self.calibration_path(cid), throttle)
        head, rows = self.simulate(path, d)
        self.finish(name, d, "shift", cid, head, rows)

    def finish(self, name, d, kind, cid, head, rows):
        self.segments.append((name, d, kind, cid, self.t))
        self.state = dict(zip(head, rows[-1]))
        self.t += rows[-1][0]

    def shift_point(self, frm, to, kind):
        g = self.ratios
        if kind == "upshift":
            return self.plan["upshift_input_rpm"][self.throttle]
        return self.plan["power_off_new_gear_input_rpm"] * g[frm] / g[to]

    def go(self):
        out = self.tool.run("gears", "data/gearbox/6t40.yaml")[0].splitlines()
        head = next(i for i, l in enumerate(out) if l.startswith("gear "))
        self.ratios = {l.split()[0]: float(l.split()[1]) for l in out[head + 1:] if len(l.split()) > 2}
        th = self.throttle
        # Launch from rest in 1st (the 1->2 layout: C1234 rigid, CB1R held, CB26 open).
        sc, _ = self.scenario(f"upshift_1_2_{th:g}pct")
        sc["powertrain"]["engine_speed0_rpm"] = 800
        sc["powertrain"]["vehicle_speed0_kmh"] = 0
        sc["powertrain"]["output_torque0_Nm"] = 0
        sc["powertrain"]["held"] = sc["powertrain"]["held"]
        self.state = None
        path, d = self.write_segment("launch_1", None, sc, self.max_cruise, None,
                                     {"time_s": [0, 0.1], "throttle_pct": [0, th]})
        h, rows = self.simulate(path, d)
        i_in = h.index("input_speed_rpm")
        up = self.shift_point("1", "2", "upshift")
        hit = next((k for k, r in enumerate(rows) if r[i_in] >= up), None)
        if hit:
            sc, _ = self.scenario(f"upshift_1_2_{th:g}pct")
            sc["powertrain"]["engine_speed0_rpm"] = 800
            sc["powertrain"]["vehicle_speed0_kmh"] = 0
            sc["powertrain"]["output_torque0_Nm"] = 0
            path, d = self.write_segment("launch_1", None, sc, rows[hit][0], None,
                                         {"time_s": [0, 0.1], "throttle_pct": [0, th]})
            h, rows = self.simulate(path, d)
        self.finish("launch_1", d, "cruise", None, h, rows)
        gears = ["1", "2", "3", "4", "5", "6"]
        for k in range(5):
            frm, to = gears[k], gears[k + 1]
            cid = f"upshift_{frm}_{to}_{th:g}pct"
            if k > 0:
                self.cruise(frm, cid, self.shift_point(frm, to, "upshift"), True, th)
            self.shift(cid, th)
        for k in range(5, 0, -1):
            frm, to = gears[k], gears[k - 1]
            cid = f"downshift_{frm}_{to}_power_off"
            self.cruise(frm, cid, self.shift_point(frm, to, "power_off"), False, 0)
            self.shift(cid, 0)
        return self.write_outputs()

    def write_outputs(self):
        cols, data = ["time_s"], []
        for name, d, kind, cid, t0 in self.segments:
            h, rows = read_rows(d)
            for c in h:
                if c not in cols:
                    cols.append(c)
            data.append((t0, h, rows))
        whole = os.path.join(self.out, "whole")
        os.makedirs(whole, exist_ok=True)
        with open(os.path.join(whole, "trajectory.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for t0, h, rows in data:
                idx = {c: i for i, c in enumerate(h)}
                for r in rows:
                    w.writerow([f"{t0 + r[0]:.6g}"] + [f"{r[idx[c]]:.9g}" if c in idx else "0" for c in cols[1:]])
        summary = {"throttle_pct": self.throttle, "calibrations": self.cal_dir or "data/shifts/all_shifts",
                   "duration_s": self.t, "segments": [], "shifts_completed": 0, "shifts_holding": 0}
        ok = True
        for name, d, kind, cid, t0 in self.segments:
            m = metrics(d)
            e = {"name": name, "kind": kind, "start_s": t0, "run": os.path.relpath(d, self.out)}
            if kind == "shift":
                sh = m.get("shift", {})
                on = yaml.safe_load(open(os.path.join(d, "config.yaml")))["powertrain"]["wedge_actuators"][0]["clutch"]
                e.update({"completed": sh.get("completed", 0) == 1, "shift_time_s": sh.get("shift_time_s"),
                          "jerk_rms_m_s3": sh.get("jerk_rms_m_s3"), "peak_current_A": sh.get("peak_current_A"),
                          "holds": m.get("final", {}).get(on + "_held", 0) == 1})
                summary["shifts_completed"] += e["completed"]
                summary["shifts_holding"] += e["holds"]
                ok = ok and e["completed"] and e["holds"]
            else:
                e["end_input_speed_rpm"] = m.get("final", {}).get("input_speed_rpm")
            summary["segments"].append(e)
        with open(os.path.join(whole, "metrics.json"), "w") as f:
            json.dump({"scenario": "shift_map", "segments": summary["segments"]}, f, indent=2)
        with open(os.path.join(self.out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2)
        shifts = [d for name, d, kind, cid, t0 in self.segments if kind == "shift"]
        self.tool.run("report", *shifts, "--out", os.path.join(self.out, "report.html"))
        for e in summary["segments"]:
            if e["kind"] == "shift":
                print(f"{e['start_s']:8.2f} s  {e['name']:28s} {'locks' if e['completed'] else 'DOES NOT LOCK'} "
                      f"in {e['shift_time_s'] if e['shift_time_s'] is not None else float('nan'):.3f} s, "
                      f"{'holds' if e['holds'] else 'DOES NOT HOLD'}, jerk RMS {e['jerk_rms_m_s3'] or 0:.1f} m/s3, "
                      f"peak {e['peak_current_A'] or 0:.2f} A")
            else:
                print(f"{e['start_s']:8.2f} s  {e['name']:28s} to {e['end_input_speed_rpm']:.0f} rpm input")
        print(f"shift map: {summary['shifts_completed']}/10 shifts lock, {summary['shifts_holding']}/10 hold, "
              f"{self.t:.1f} s simulated -> {self.out}/ (summary.json, report.html, whole/)")
        return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/app/wedgeshift"))
    ap.add_argument("--calibrations", default="", help="batch output folder (DIR/<ID>/calibration.yaml)")
    ap.add_argument("--optimise", action="store_true",
                    help="first optimise the map's ten problems (default solver and budget) into "
                         "OUT/optimised/ and run the map with those calibrations")
    ap.add_argument("--max-evaluations", type=int, default=0,
                    help="with --optimise: at most this many simulations per problem (default: each "
                         "problem's own budget)")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs/shift_map"))
    ap.add_argument("--throttle-pct", type=float, default=30, help="15, 30 or 50 (the plan's throttles)")
    ap.add_argument("--max-cruise-s", type=float, default=30.0, help="longest cruise between two shifts")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every shift locks and holds")
    a = ap.parse_args()
    if a.throttle_pct == int(a.throttle_pct):
        a.throttle_pct = int(a.throttle_pct)
    ok = ShiftMap(a).go()
    sys.exit(0 if ok or not a.check else 1)


if __name__ == "__main__":
    main()
