#!/usr/bin/env python3
"""Generate the scenario, starting calibration and optimiser problem of every 6T40 shift.

    python3 docs/scripts/gen_all_shifts.py [--tool build/app/wedgeshift] [--plan data/layouts/all_shifts_plan.yaml]

Reads the shift plan (data/layouts/all_shifts_plan.yaml: shifts, throttles, shift points,
constraint limits) and the actuator layouts it names (data/layouts/6t40_wedge.yaml,
6t40_hydraulic.yaml), and writes, per shift and throttle (ID = upshift_2_3_30pct,
downshift_3_2_power_off, kickdown_2_1_50pct):

  data/scenarios/all_shifts/ID.yaml            the shift from a settled state in the old gear
  data/scenarios/all_shifts/hydraulic/ID.yaml  the same shift with the hydraulic baseline layout
  data/shifts/all_shifts/ID.yaml               the starting calibration (position tracking)
  data/optim/all_shifts/ID.yaml                the optimiser problem (1->2 family)
and data/optim/all_shifts.yaml, the batch of all of them (one KENNFELD map per shift over
throttle). Nothing here is hand-tuned per shift:

1. Settle run (`wedgeshift simulate`): the old gear at the shift point (plan: the input speed
   in the old gear), constant throttle, the clutch common to both gears locked rigidly, the
   off-going clutch's dual wedge held (`powertrain.held`) at a current from the reaction it
   must carry, the on-coming one on its neutral, for settle_time_s. The shift scenario starts
   from the run's last row: engine and vehicle speed, the output-shaft torque (wind-up), the
   held block's rotation and rate. A held block is static friction's business (MODEL.md §3):
   the run finds where motor torque, spring pack and interface settle, on the slope the
   reaction drags it onto (sign of orientation x clutch torque, checked after a first run).
2. Starting calibration: the phase shape of the shipped family (upshift: data/shifts/
   upshift_1_2_50pct.yaml; power-off downshift: downshift_2_1_power_off.yaml; kick-down: the
   off-going clutch slips to let the engine raise the input speed, the on-coming takes over at
   synchronism), with desired F_n levels from statics: the on-coming clutch's share of the
   turbine torque in the new gear (the `gears` table) at mu_k N R_cp, plus the torque that sheds
   (or raises) the input speed in a target time. One factor on the inertia-phase level is
   searched (ascending list) until the shift completes within its family's time limit; the
   first that does is the start. If none does, the shift is written with the last factor and
   reported as not completing (the batch then names it infeasible).
3. Problem: the free variables and objective of the family (upshift_1_2_slope_a.yaml,
   downshift_2_1_power_off.yaml), bounds 0.4-1.8 x each start value, objective references =
   the starting calibration's metrics (so the start scores 1 per term), the family's limits.

The numbers move when the physics does: rerun this script after a model change (it rewrites
every generated file; nothing else depends on their exact values). It also prints a table of
the starting metrics.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys
import tempfile

import yaml

import wedgeshift_cli
from wedgeshift_cli import ROOT
PHASES_UP = ["fill", "torque", "inertia", "end"]
PHASES_DOWN = ["fill", "inertia", "torque", "end"]
RELEASE_N = -1300.0  # desired F_n that parks a released block halfway back (upshift_1_2_50pct.yaml)


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def fmt(x, nd=4):
    """Short, stable number text."""
    if abs(x) >= 100:
        return f"{x:.0f}" if nd <= 4 else f"{x:.1f}"
    return f"{float(f'{x:.{nd}g}'):g}"


class Tool(wedgeshift_cli.Tool):
    def __init__(self, exe):
        super().__init__(exe, "gen_all_shifts")

    def gears(self, gearbox):
        """{gear: {'ratio': r, 'slip': {clutch: per input speed}, 'torque': {clutch: per T_in}}}"""
        lines = self.run("gears", gearbox)[0].splitlines()
        head = next(l for l in lines if l.startswith("gear "))
        clutches = head.split(":")[1].split("locked")[0].split()
        out = {}
        for l in lines[lines.index(head) + 1:]:
            w = l.split()
            if len(w) < 2 + len(clutches):
                continue
            g = {"ratio": float(w[1]),
                 "slip": dict(zip(clutches, map(float, w[2:2 + len(clutches)]))),
                 "torque": {}}
            rest = w[2 + len(clutches):]
            for i in range(0, len(rest) - 1, 2):
                g["torque"][rest[i]] = float(rest[i + 1])
            out[w[0]] = g
        return out

    def simulate(self, scenario_path, out_dir, allow_cut=False):
        """The run's metrics.json. With allow_cut, a run refused only because its shift-metric
        window does not fit in t_end_s (a shift longer than the family's limit: issue 20 §6)
        returns its partial metrics with window_cut = 1 instead of stopping the script."""
        _, cut = self.run("simulate", scenario_path, "--out", out_dir,
                          tolerate=lambda code, err: allow_cut and "cuts the shift-metric window" in err)
        with open(os.path.join(out_dir, "metrics.json")) as f:
            metrics = json.load(f)
        metrics["window_cut"] = 1.0 if cut else 0.0
        return metrics


def last_row(run_dir):
    with open(os.path.join(run_dir, "trajectory.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: float(v) for k, v in rows[-1].items()}


def flat_metrics(m, prefix=""):
    out = {}
    for k, v in m.items():
        if isinstance(v, dict):
            out.update(flat_metrics(v, prefix + k + "."))
        elif isinstance(v, (int, float)):
            out[prefix + k] = float(v)
    return out


class Generator:
    def __init__(self, tool, plan_path):
        self.tool = tool
        self.plan_path = os.path.relpath(plan_path, ROOT)
        self.plan = load(plan_path)
        base = os.path.dirname(plan_path)
        self.layout_file = os.path.relpath(os.path.join(base, self.plan["layout"]), ROOT)
        self.hyd_layout_file = os.path.relpath(os.path.join(base, self.plan["hydraulic_layout"]), ROOT)
        self.layout = load(os.path.join(ROOT, self.layout_file))
        self.hyd_layout = load(os.path.join(ROOT, self.hyd_layout_file))
        self.pt = {k: os.path.normpath(os.path.join(base, v))
                   for k, v in self.plan["powertrain"].items()}
        self.gear = tool.gears(os.path.relpath(self.pt["gearbox"], ROOT))
        gb = load(self.pt["gearbox"])
        self.gear_locked = {g["name"]: g["locked"] for g in gb["gears"]}
        self.wedge = {a["clutch"]: a for a in self.layout["actuators"]}
        self.hyd = {a["clutch"]: a for a in self.hyd_layout["actuators"]}
        # Hardware (one set for every wedge in the shipped layout; per clutch if it differs).
        self.hw = {}
        for c, a in self.wedge.items():
            h = load(os.path.normpath(os.path.join(ROOT, os.path.dirname(self.layout_file), a["hardware"])))
            self.hw[c] = h
        self.hydhw = {}
        for c, a in self.hyd.items():
            self.hydhw[c] = load(os.path.normpath(os.path.join(ROOT, os.path.dirname(self.hyd_layout_file), a["hardware"])))
        veh = load(self.pt["vehicle"])
        self.kmh_per_out_rpm = 2 * math.pi / 60 * veh["R_tr_m"] / veh["i_d"] * 3.6
        self.J_t = load(self.pt["converter"])["J_t_kgm2"]
        self.J_e = load(self.pt["engine"])["J_e_kgm2"]
        self.report = []
        self.verbose = False

    # --- statics of one actuator -----------------------------------------------------------
    def wedge_consts(self, c):
        h = self.hw[c]
        r_tan = h["R_wb_m"] * math.tan(math.radians(h["alpha_deg"]))
        cl = h["clutch"]
        return {
            "r_tan": r_tan,
            "F_per_A": h["n"] * h["K_t_Nm_per_A"] / r_tan,  # frictionless static F_n per ampere
            "Nm_per_N_k": cl["mu_k"] * cl["N_interfaces"] * cl["R_cp_m"],
            "Nm_per_N_s": cl["mu_s"] * cl["N_interfaces"] * cl["R_cp_m"],
            "S_wb0": h["S_wb0_m"], "k_wp": h["k_wp_N_per_m"], "I_max": h["I_max_A"],
        }

    # --- one case ----------------------------------------------------------------------------
    def clutches(self, frm, to):
        old, new = set(self.gear_locked[frm]), set(self.gear_locked[to])
        common = sorted(old & new)
        off = sorted(old - new)
        on = sorted(new - old)
        if len(common) != 1 or len(off) != 1 or len(on) != 1:
            sys.exit(f"gen_all_shifts: {frm}->{to} is not a single-step clutch-to-clutch shift")
        return common[0], off[0], on[0]

    def case_id(self, s, th):
        if s["kind"] == "power_off":
            return f"downshift_{s['from_gear']}_{s['to_gear']}_power_off"
        return f"{s['kind']}_{s['from_gear']}_{s['to_gear']}_{th:g}pct"

    def shift_point(self, s, th):
        """(input rpm in the old gear, vehicle km/h) at the command."""
        r_old, r_new = self.gear[s["from_gear"]]["ratio"], self.gear[s["to_gear"]]["ratio"]
        if s["kind"] == "upshift":
            w_in = self.plan["upshift_input_rpm"][th]
        elif s["kind"] == "kickdown":
            w_in = self.plan["kickdown_input_rpm"][th]
        else:
            w_in = self.plan["power_off_new_gear_input_rpm"] * r_old / r_new
        return w_in, w_in / r_old * self.kmh_per_out_rpm

    def actuator_text(self, c, indent, current, theta0=None, theta_dot0=None, hydraulic=False,
                      p0=None, s0=None):
        pad = " " * indent
        if hydraulic:
            a = self.hyd[c]
            hw = os.path.relpath(os.path.join(ROOT, os.path.dirname(self.hyd_layout_file), a["hardware"]),
                                 self._out_dir)
            t = f"{pad}- clutch: {c}\n{pad}  hardware: {hw}\n{pad}  pressure: {fmt(current)}\n"
            if p0 is not None:
                t += f"{pad}  p0_bar: {fmt(p0, 6)}\n{pad}  s0_m: {fmt(s0, 6)}\n"
            return t
        a = self.wedge[c]
        hw = os.path.relpath(os.path.join(ROOT, os.path.dirname(self.layout_file), a["hardware"]),
                             self._out_dir)
        t = (f"{pad}- clutch: {c}\n{pad}  orientation: {a['orientation']}\n"
             f"{pad}  hardware: {hw}\n{pad}  current: {fmt(current, 6)}\n")
        if theta0 is not None:
            t += f"{pad}  theta_wb0_rad: {theta0:.6g}\n"
        if theta_dot0 is not None and abs(theta_dot0) > 1e-9:
            t += f"{pad}  theta_wb_dot0_rad_s: {theta_dot0:.6g}\n"
        return t

    def powertrain_head(self, common, held, shift=None):
        rel = lambda p: os.path.relpath(p, self._out_dir)
        t = (f"  engine: {rel(self.pt['engine'])}\n  converter: {rel(self.pt['converter'])}\n"
             f"  gearbox: {rel(self.pt['gearbox'])}\n  vehicle: {rel(self.pt['vehicle'])}\n"
             f"  locked: [{common}]\n  held: [{held}]\n")
        if shift:
            t += f"  shift: {shift}\n"
        return t

    def settle(self, s, th, common, off, on, tmp):
        """Settle run in the old gear; returns the last row and the hold current/slope."""
        w_in, v = self.shift_point(s, th)
        g_old = self.gear[s["from_gear"]]
        kc = self.wedge_consts(off)
        power_on = th > 0
        # Engine guess: some converter slip under load, none coasting (the run settles it).
        w_e = w_in * (1.08 if power_on else 1.0)
        orient = self.wedge[off]["orientation"]
        # Sign of the clutch-torque signal: opposite to the gear table's locked torque per
        # input torque (checked on scenario e), the turbine torque's sign power-on/off.
        lam_sign = -math.copysign(1.0, g_old["torque"][off]) * (1.0 if power_on else -1.0)
        W = 1 if orient * lam_sign >= 0 else -1
        I = 2.5
        row = None
        v0 = v  # start speed of the settle run, moved so that it ends at the shift point
        for attempt in range(8):
            F_guess = I * kc["F_per_A"]
            theta0 = W * (kc["S_wb0"] + F_guess / kc["k_wp"]) / kc["r_tan"]
            self._out_dir = tmp
            text = (f"name: settle\nkind: powertrain\nt_end_s: {self.plan['settle_time_s']}\n"
                    f"sample_rate_Hz: 100\npowertrain:\n" + self.powertrain_head(common, off) +
                    "  wedge_actuators:\n" +
                    self.actuator_text(on, 4, 0) +
                    self.actuator_text(off, 4, W * I, theta0) +
                    f"  throttle: {th:g}\n  engine_speed0_rpm: {w_e:.1f}\n"
                    f"  vehicle_speed0_kmh: {v0:.4f}\n")
            path = os.path.join(tmp, "settle.yaml")
            with open(path, "w") as f:
                f.write(text)
            run = os.path.join(tmp, "settle_run")
            shutil.rmtree(run, ignore_errors=True)
            self.tool.simulate(path, run)
            row = last_row(run)
            lam = row[f"{off}_clutch_torque_Nm"]
            W_need = 1 if orient * lam >= 0 else -1
            # Hold current: the frictionless static force for 1.6x the static capacity the
            # reaction needs, within [1 A, 0.8 I_max].
            F_need = 1.6 * abs(lam) / kc["Nm_per_N_s"]
            I_need = min(max(F_need / kc["F_per_A"], 1.0), 0.8 * kc["I_max"])
            dv = row["vehicle_speed_kmh"] - v
            if (W_need == W and abs(I_need - I) < 0.05 and row[f"{off}_held"] > 0.5 and
                    abs(dv) < 0.05 * max(v, 5.0)):
                break
            W, I = W_need, I_need
            v0 = max(v0 - dv, 0.0)
        if row[f"{off}_held"] < 0.5:
            sys.exit(f"gen_all_shifts: {self.case_id(s, th)}: the off-going {off} does not hold "
                     f"the old gear in the settle run")
        return row, W * I, W

    def calibration(self, s, th, kind, off, on, row, factor, cid, L):
        g_old, g_new = self.gear[s["from_gear"]], self.gear[s["to_gear"]]
        kon, koff = self.wedge_consts(on), self.wedge_consts(off)
        T_t = row["turbine_torque_Nm"]
        w_old = row["input_speed_rpm"] * math.pi / 30
        w_new = w_old * g_new["ratio"] / g_old["ratio"]
        dw = abs(w_new - w_old)
        F_off0 = row[f"{off}_F_n_N"]
        # On-coming share of the turbine torque in the new gear, at mu_k (the `gears` table).
        k_on = abs(g_new["torque"][on])
        k_off = abs(g_old["torque"][off])
        F_carry = k_on * abs(T_t) / kon["Nm_per_N_k"]
        # The on-coming slope: the one the new gear's reaction drags the block onto (as the held
        # off-going block's, settle()). The §4.1 rule (the slip at the command) gives the same
        # slope for every upshift and power-off downshift; a kick-down's on-coming clutch slips
        # the other way before sync (it would raise the input with the car's energy) and takes
        # its reaction after the input flares through sync, so the rule's slope is self-weakening
        # under the new gear's reaction: once locked, the block is stuck and the motor cannot
        # raise F_n above n K_t I_max / (R_wb tan a + mu_s R_cp) (~510 N, MODEL.md §3), far below
        # the ~920-1500 N the 2->1 needs to hold 1st power-on, and a break-away never recovers
        # (the 2->1 at 30/50 % of session 7). On the reaction's slope the catch is
        # self-reinforcing: the clutch grabs as the input passes sync and F_n grows until it
        # holds. `wrong_slope` (shift.md) is the switch that selects the slope the rule rejects.
        orient_on = self.wedge[on]["orientation"]
        W_rule = 1 if orient_on * g_old["slip"][on] >= 0 else -1
        lam_sign = -math.copysign(1.0, g_new["torque"][on]) * (1.0 if th > 0 else -1.0)
        W_reaction = 1 if orient_on * lam_sign >= 0 else -1
        if (W_rule != W_reaction) != (kind == "kickdown"):
            sys.exit(f"gen_all_shifts: {cid}: the §4.1 slope and the reaction's slope of {on} "
                     f"{'differ' if W_rule != W_reaction else 'agree'}, not expected for a {kind}")
        t_lim = L["shift_time_s"]
        lines = [f"name: {cid}", f"kind: {'upshift' if kind == 'upshift' else 'downshift'}",
                 f'from_gear: "{s["from_gear"]}"', f'to_gear: "{s["to_gear"]}"',
                 f"command_time_s: {self.plan['command_time_s']}",
                 f"time_limit_s: {fmt(max(1.5, t_lim + 0.3))}"]
        if W_rule != W_reaction:
            lines.append("wrong_slope: true   # the reaction's slope, not the command slip's (§4.1): "
                         "see gen_all_shifts.py calibration()")
        prof = lambda ts, fs: "{time_s: [" + ", ".join(fmt(x) for x in ts) + "], F_n_N: [" + \
            ", ".join(fmt(x) for x in fs) + "]}"
        phases = []
        if kind == "upshift":
            # The on-coming clutch carries the turbine torque and sheds the input speed
            # (J_t dω) in ~0.3 s; the factor scales the inertia-phase level.
            F_i = factor * k_on * (abs(T_t) + self.J_t * dw / 0.3) / kon["Nm_per_N_k"]
            F_t = max(1.3 * F_carry, 150.0)
            F_i = max(F_i, 1.1 * F_t)
            F_e = max(2.0 * F_carry, 1.1 * F_i)
            lines += ["slip_threshold_rpm: 80", "lock_slip_rpm: 2"]
            phases = [
                ("fill", 0.10, None, prof([0, 0.08, 0.10], [-200, 0, 100]),
                 prof([0, 0.10], [F_off0, 0.85 * F_off0])),
                ("torque", 0.15, "offgoing_torque_zero", prof([0, 0.15], [100, F_t]),
                 prof([0, 0.15], [0.85 * F_off0, RELEASE_N])),
                ("inertia", 0.60, "oncoming_slip_below", prof([0, 0.05, 0.6], [F_t, F_i, 1.1 * F_i]),
                 fmt(RELEASE_N)),
                ("end", 0.25, None, prof([0, 0.12, 0.25], [1.1 * F_i, F_e, F_e]), fmt(RELEASE_N)),
            ]
        elif kind == "power_off":
            # Coasting, the on-coming clutch raises the input speed with the vehicle's energy
            # (downshift_2_1_power_off.yaml); then it approaches sync near the coast reaction.
            F_i = factor * k_on * (abs(T_t) + self.J_t * dw / 0.4) / kon["Nm_per_N_k"]
            F_c = max(F_carry, 100.0)
            F_t = max(1.7 * F_c, 0.3 * F_i)
            F_e = max(2.6 * F_c, F_t)
            lines += ["slip_threshold_rpm: 150", "lock_slip_rpm: 2"]
            phases = [
                ("fill", 0.08, None, prof([0, 0.06, 0.08], [-200, 0, 100]),
                 prof([0, 0.08], [F_off0, 0.65 * F_off0])),
                ("inertia", 0.60, "oncoming_slip_below", prof([0, 0.06, 0.6], [100, F_i, F_i]),
                 prof([0, 0.03], [0.65 * F_off0, RELEASE_N])),
                ("torque", 0.20, None, prof([0, 0.08, 0.20], [F_i, F_t, F_t]), fmt(RELEASE_N)),
                ("end", 0.25, None, prof([0, 0.10, 0.25], [F_t, F_e, F_e]), fmt(RELEASE_N)),
            ]
        else:  # kickdown: power-on downshift
            # The off-going clutch slips below its carrying force so that the turbine torque
            # raises the input speed (J_t dω in ~0.3 s); the on-coming one waits at its kiss
            # point and takes the torque near sync. The factor scales the off-going slip level
            # (a larger factor: more capacity kept, a slower inertia phase).
            factor, threshold = factor
            F_hold_off = k_off * abs(T_t) / koff["Nm_per_N_k"]
            # The inertia phase in the time the limit leaves (fill, catch): the engine and the
            # input take (J_e + J_t) dw / t_I of the turbine torque, the rest the off-going carries.
            t_I = t_lim - 0.08 - 0.05
            F_s = factor * k_off * max(abs(T_t) - (self.J_e + self.J_t) * dw / t_I, 0.15 * abs(T_t)) / koff["Nm_per_N_k"]
            # factor = (off-going slip level, on-coming slip threshold in rpm): near sync the
            # on-coming clutch must stop the input's acceleration, not only carry the torque.
            F_t = max(1.5 * F_carry, 150.0)
            F_e = max(2.5 * F_carry, F_t)
            lines += [f"slip_threshold_rpm: {threshold:g}", "lock_slip_rpm: 2"]
            # The on-coming clutch waits at its contact point with no force: on the reaction's
            # slope it grabs by itself as the input flares through sync (self-reinforcing), and
            # any force before sync drags the input up with the car's energy (at the 100 N
            # kiss level of the upshift, ~30 N·m of output torque in the 3->2 at 30 %: dip 152
            # against 122 N·m at 0 N, and 132 against 96 N·m with the 50 rpm threshold).
            phases = [
                ("fill", 0.08, None, prof([0, 0.06, 0.08], [-200, 0, 100]),
                 prof([0, 0.08], [F_off0, max(1.05 * F_hold_off, F_s)])),
                ("inertia", t_lim - 0.08, "oncoming_slip_below", "0",
                 prof([0, 0.05, t_lim - 0.08], [max(1.05 * F_hold_off, F_s), F_s, F_s])),
                ("torque", 0.15, None, prof([0, 0.04, 0.15], [0, F_t, F_t]),
                 prof([0, 0.04], [F_s, RELEASE_N])),
                ("end", 0.25, None, prof([0, 0.12, 0.25], [F_t, F_e, F_e]), fmt(RELEASE_N)),
            ]
        lines += ["control: position",
                  "tracking: {Kp_A_per_rad: 0.5, Ki_A_per_rad_s: 5.0, Kd_A_s_per_rad: 0.012}",
                  "phases:"]
        hyd_lines = list(lines)
        hyd_lines[0] += "_hydraulic"
        for name, dur, end, fon, foff in phases:
            for L in (lines, hyd_lines):
                L.append(f"  - name: {name}")
                L.append(f"    duration_s: {fmt(dur)}")
                if end:
                    L.append(f"    end_when: {end}")
            lines.append(f"    oncoming_force: {fon}")
            lines.append(f"    offgoing_force: {foff}")
            # The hydraulic baseline follows the same forces: p = (F_n + F_return)/A_p, 0 when
            # released (hydraulic_6t40.yaml).
            hon = self.hydhw[on]
            if name == "fill":
                # A piston must first fill its stroke: a pulse at p_fill for the stroke's time,
                # ds/dt = (A_p p - F_return)/c_fill (hydraulic_6t40.yaml), then the kiss level.
                p_fill = 3.5
                t_fill = hon["s_fill_m"] * hon["c_fill_Ns_per_m"] / (hon["A_p_m2"] * p_fill * 1e5 - hon["F_return_N"])
                p_kiss = (100 + hon["F_return_N"]) / hon["A_p_m2"] / 1e5
                t_fill = min(t_fill, 0.8 * dur)
                pon = ("{time_s: [0, " + fmt(t_fill) + ", " + fmt(t_fill + 0.1 * dur) + ", " + fmt(dur) +
                       "], pressure_bar: [" + fmt(p_fill) + ", " + fmt(p_fill) + ", " + fmt(p_kiss) + ", " +
                       fmt(p_kiss) + "]}")
            else:
                pon = self.pressure_profile(fon, hon)
            hyd_lines.append(f"    oncoming_pressure: {pon}")
            hyd_lines.append(f"    offgoing_pressure: {self.pressure_profile(foff, self.hydhw[off])}")
        info = {"F_carry": F_carry, "F_off0": F_off0, "F_hold_off": k_off * abs(T_t) / koff["Nm_per_N_k"],
                "hydraulic": "\n".join(hyd_lines) + "\n"}
        return "\n".join(lines) + "\n", info

    @staticmethod
    def pressure_profile(force_text, hyd):
        # F_n = 0 is a filled piston at its kiss point (the kick-downs' on-coming wait): the
        # return spring's pressure; below 0 the wedge retracts, the piston drains.
        p = lambda F: max(0.0, (F + hyd["F_return_N"]) / hyd["A_p_m2"] / 1e5) if F >= 0 else 0.0
        if not force_text.startswith("{"):
            return fmt(p(float(force_text)))
        d = yaml.safe_load(force_text)
        return "{time_s: [" + ", ".join(fmt(x) for x in d["time_s"]) + "], pressure_bar: [" + \
            ", ".join(fmt(p(F)) for F in d["F_n_N"]) + "]}"

    def limits(self, kind, th, s=None, row=None):
        """The problem's constraint limits: the plan's family (1->2 at 15 % or 30/50 %, 2->1
        power-off). Kick-downs take the power-on family's, with two limits derived from the
        model at their operating point (plan `kickdown_limits`, README "kick-down limits"):
        - the output torque may sag to zero but not reverse: dip <= the pre-shift output torque
          (a reversal crosses the driveline lash, and means the on-coming clutch raises the
          input with the car's energy: a power-off downshift the driver did not ask for);
        - the shift time is what the engine can deliver: t_I,min = (J_e + J_t) dw_in / T_e is
          the inertia phase with the engine's whole torque raising its own and the input's
          speed by dw_in (MODEL.md §4: J_e dw_e/dt = T_e - T_p, J_t dw_t/dt = T_t - T_in; near
          coupling T_p ~ T_t, so with the output at zero all of T_e goes into (J_e + J_t)); the
          limit is the family's or, where that is shorter, fill + t_I,min / share + catch, the
          inertia phase taking on average `engine_share` of the engine's torque."""
        L = dict(self.plan["limits"]["common"])
        fam = "power_off" if kind == "power_off" else ("light" if th <= 15 else "part")
        L.update(self.plan["limits"][fam])
        if kind == "kickdown":
            k = self.plan["kickdown_limits"]
            r_old, r_new = self.gear[s["from_gear"]]["ratio"], self.gear[s["to_gear"]]["ratio"]
            dw = row["input_speed_rpm"] * math.pi / 30 * (r_new / r_old - 1.0)
            T_e = row["engine_torque_Nm"]
            t_I_min = (self.J_e + self.J_t) * dw / T_e
            t_derived = k["fill_s"] + t_I_min / k["engine_share"] + k["catch_s"]
            # Rounded down to 0.1 N·m (the problem file's digits): never a reversal allowed.
            L["output_torque_dip_Nm"] = math.floor(10.0 * row["output_torque_Nm"]) / 10.0
            L["shift_time_s"] = max(L["shift_time_s"], t_derived)
            L["_derivation"] = (f"dw_in {dw:.1f} rad/s, T_e {T_e:.1f} N·m, t_I,min = (J_e + J_t) dw_in / T_e "
                                f"= {t_I_min:.3f} s, fill {k['fill_s']:g} + t_I,min / {k['engine_share']:g} "
                                f"+ catch {k['catch_s']:g} = {t_derived:.3f} s; pre-shift output torque "
                                f"{row['output_torque_Nm']:.1f} N·m")
        return L

    def run_case(self, s, th, tmp):
        cid = self.case_id(s, th)
        kind = s["kind"]
        common, off, on = self.clutches(s["from_gear"], s["to_gear"])
        row, I_hold, W_hold = self.settle(s, th, common, off, on, tmp)
        L = self.limits(kind, th, s, row)
        derivation = L.pop("_derivation", None)
        scen_dir = os.path.join(ROOT, "data/scenarios/all_shifts")
        shift_dir = os.path.join(ROOT, "data/shifts/all_shifts")
        optim_dir = os.path.join(ROOT, "data/optim/all_shifts")
        hyd_dir = os.path.join(scen_dir, "hydraulic")
        for d in (scen_dir, shift_dir, optim_dir, hyd_dir):
            os.makedirs(d, exist_ok=True)
        t_end = self.plan["command_time_s"] + L["shift_time_s"] + 0.35
        w_in, v_plan = self.shift_point(s, th)

        def scenario_text(hydraulic):
            self._out_dir = hyd_dir if hydraulic else scen_dir
            shift_rel = os.path.relpath(os.path.join(shift_dir, "hydraulic" if hydraulic else "", cid + ".yaml"),
                                        self._out_dir)
            if hydraulic:
                hyd = self.hydhw[off]
                p0 = (row[f"{off}_F_n_N"] + hyd["F_return_N"]) / hyd["A_p_m2"] / 1e5
                acts = ("  hydraulic_actuators:\n" + self.actuator_text(on, 4, 0, hydraulic=True) +
                        self.actuator_text(off, 4, p0, hydraulic=True, p0=p0, s0=hyd["s_fill_m"]))
            else:
                acts = ("  wedge_actuators:\n" + self.actuator_text(on, 4, 0) +
                        self.actuator_text(off, 4, I_hold, row[f"{off}_theta_wb_rad"],
                                           row[f"{off}_theta_wb_dot_rad_s"]))
            head = (f"# GENERATED by docs/scripts/gen_all_shifts.py from {self.plan_path} and "
                    f"{self.hyd_layout_file if hydraulic else self.layout_file}: do not edit, rerun it.\n"
                    f"# {s['from_gear']}->{s['to_gear']} {kind.replace('_', '-')} at {th:g} % throttle: "
                    f"on-coming {on}, off-going {off}, {common} locked throughout.\n"
                    f"# Start: the last row of a {self.plan['settle_time_s']} s settle run in "
                    f"{s['from_gear']} from the shift point ({w_in:.0f} rpm input, {v_plan:.1f} km/h):\n"
                    f"# engine {row['engine_speed_rpm']:.1f} rpm, input {row['input_speed_rpm']:.1f} rpm, "
                    f"{row['vehicle_speed_kmh']:.3f} km/h, turbine torque {row['turbine_torque_Nm']:.2f} N·m, "
                    f"output torque {row['output_torque_Nm']:.2f} N·m;\n"
                    f"# {off} held {'by its piston at the pressure of the same F_n' if hydraulic else f'on Slope {chr(65) if W_hold > 0 else chr(66)} at {I_hold:.3g} A'}, "
                    f"F_n {row[f'{off}_F_n_N']:.0f} N against a reaction of {row[f'{off}_clutch_torque_Nm']:.2f} N·m.\n")
            name = cid + ("_hydraulic" if hydraulic else "")
            return (head + f"name: {name}\nkind: powertrain\nt_end_s: {fmt(t_end)}\nsample_rate_Hz: 1000\n"
                    "powertrain:\n" + self.powertrain_head(common, off, shift_rel) + acts +
                    f"  throttle: {th:g}\n  engine_speed0_rpm: {row['engine_speed_rpm']:.3f}\n"
                    f"  vehicle_speed0_kmh: {row['vehicle_speed_kmh']:.5f}\n"
                    f"  output_torque0_Nm: {row['output_torque_Nm']:.4f}\n")

        scen_path = os.path.join(scen_dir, cid + ".yaml")
        with open(scen_path, "w") as f:
            f.write(scenario_text(False))
        # Search the one factor: every candidate is simulated; the start is the first
        # (in list order) that completes within the family's time limit and meets every
        # constraint, else the completing one with the least summed relative violation.
        factors = ([1.0, 1.5, 2.2, 3.2, 4.5] if kind != "kickdown"
                   else [(f, thr) for thr in (20, 50) for f in (0.2, 0.35, 0.5, 0.65, 0.8, 1.0)])
        tried = []
        for fac in factors:
            cal, info = self.calibration(s, th, kind, off, on, row, fac, cid, L)
            with open(os.path.join(shift_dir, cid + ".yaml"), "w") as f:
                f.write(cal)
            run = os.path.join(tmp, "run_" + cid)
            shutil.rmtree(run, ignore_errors=True)
            m = flat_metrics(self.tool.simulate(os.path.relpath(scen_path, ROOT), run, allow_cut=True))
            # Done: locked in time and still locked at the end (a lock that breaks away again
            # under the new gear's reaction is no shift); a run whose metric window was cut
            # shifted too slowly.
            done = (m.get("shift.completed", 0) > 0.5 and m.get("shift.shift_time_s", 9) <= L["shift_time_s"]
                    and m.get(f"final.{on}_held", 0) > 0.5 and m.get("window_cut", 0) == 0)
            viol = sum(max(0.0, m.get("shift." + k, 0.0) / L[k] - 1.0) for k in L) if done else math.inf
            tried.append((fac, m, done, viol, cal, info))
            if self.verbose:
                print(f"  {cid} factor {fac}: " + ("violation %.3g " % viol) + " ".join(
                    f"{k} {m.get('shift.' + k, float('nan')):.4g}" for k in L), flush=True)
        feasible = [t for t in tried if t[3] == 0.0]
        fac, m, ok, viol, cal, info = (feasible[0] if feasible else  # ties (to 1 %): the first
                                       min(tried, key=lambda t: round(t[3], 2)))
        hdr = (f"# GENERATED by docs/scripts/gen_all_shifts.py ({self.plan_path}): the starting "
               f"calibration of {cid}, do not edit, rerun it.\n"
               f"# Position tracking; levels from statics: on-coming {on} carries "
               f"~{info['F_carry']:.0f} N in {s['to_gear']} (mu_k N R_cp), off-going {off} starts at "
               f"its held {info['F_off0']:.0f} N.\n# Level factor {fac} of {factors}: "
               + ("the first that completes and meets every limit of the problem.\n" if feasible else
                  f"no factor meets every limit; the least violation ({viol:.3g}, summed relative).\n"))
        with open(os.path.join(shift_dir, cid + ".yaml"), "w") as f:
            f.write(hdr + cal)
        os.makedirs(os.path.join(shift_dir, "hydraulic"), exist_ok=True)
        with open(os.path.join(shift_dir, "hydraulic", cid + ".yaml"), "w") as f:
            f.write(hdr.replace("the starting calibration of", "the hydraulic baseline of") +
                    "# Pressures p = (F_n + F_return)/A_p of the wedge calibration's desired F_n "
                    "(0 where it releases).\n" + info["hydraulic"])
        with open(os.path.join(hyd_dir, cid + ".yaml"), "w") as f:
            f.write(scenario_text(True))
        if feasible:
            m = feasible[0][1]
        else:  # rerun the chosen one so that the written files and the metrics agree
            if m.get("window_cut", 0) > 0:
                # Its shift is longer than the limit: the scenario runs long enough for the
                # metric window (lock + 0.3 s) of this calibration, so it reports its metrics.
                t_end = m["shift.shift_time_s"] + self.plan["command_time_s"] + 0.35
                with open(scen_path, "w") as f:
                    f.write(scenario_text(False))
            run = os.path.join(tmp, "run_" + cid)
            shutil.rmtree(run, ignore_errors=True)
            m = flat_metrics(self.tool.simulate(os.path.relpath(scen_path, ROOT), run))
        ok = ok and viol == 0.0
        chosen = (fac, m, ok)
        fac, m, ok = chosen
        self.write_problem(cid, kind, th, on, off, m, L, info, derivation)
        holds = (m.get("shift.completed", 0) > 0.5 and m.get(f"final.{on}_held", 0) > 0.5)
        self.report.append((cid, fac, ok, m, on, off, holds,
                            [k for k in L if m.get("shift." + k, 0.0) > L[k]]))
        print(f"{cid:32s} factor {str(fac):10s} {'feasible' if ok else 'INFEASIBLE START'} "
              f"t {m.get('shift.shift_time_s', float('nan')):.3f} s jerk {m.get('shift.jerk_rms_m_s3', float('nan')):.1f} "
              f"I {m.get('shift.peak_current_A', float('nan')):.2f} A dip {m.get('shift.output_torque_dip_Nm', float('nan')):.0f} "
              f"flare {m.get('shift.engine_flare_rpm', float('nan')):.0f} tie {m.get('shift.tie_up_torque_Nm', float('nan')):.0f} "
              f"Fpk {m.get('shift.oncoming_peak_F_n_N', float('nan')):.0f}", flush=True)
        return cid

    def write_problem(self, cid, kind, th, on, off, m, L, info, derivation=None):
        P = "powertrain.shift.phases."
        if kind == "upshift":
            var = [(P + "torque.duration_s", 0.05, 0.3),
                   (P + "torque.oncoming_force.F_n_N[1]", None, None),
                   (P + "inertia.oncoming_force.F_n_N[0]", None, None),
                   (P + "inertia.oncoming_force.F_n_N[1]", None, None),
                   (P + "inertia.oncoming_force.time_s[1]", 0.01, 0.3),
                   (P + "inertia.oncoming_force.F_n_N[2]", None, None)]
        elif kind == "power_off":
            var = [(P + "fill.duration_s", 0.04, 0.2),
                   (P + "inertia.oncoming_force.F_n_N[1]", None, None),
                   (P + "inertia.oncoming_force.time_s[1]", 0.01, 0.3),
                   (P + "inertia.oncoming_force.F_n_N[2]", None, None),
                   (P + "torque.oncoming_force.F_n_N[1]", None, None)]
        else:
            # The off-going slip level from released to carrying (0.05-1.2 x the force that
            # carries the old gear at mu_k): 0.4-1.8 x a start near release is no range.
            lo_s, hi_s = 0.05 * info["F_hold_off"], 1.2 * info["F_hold_off"]
            var = [(P + "fill.duration_s", 0.04, 0.2),
                   (P + "inertia.offgoing_force.F_n_N[1]", lo_s, hi_s),
                   (P + "inertia.offgoing_force.time_s[1]", 0.01, 0.3),
                   (P + "inertia.offgoing_force.F_n_N[2]", lo_s, hi_s),
                   (P + "torque.oncoming_force.F_n_N[1]", None, None),
                   (P + "torque.oncoming_force.time_s[1]", 0.02, 0.12),
                   # The off-going release at the handover: released before the on-coming
                   # clutch has caught, the output torque falls through zero (the 2->1 at 15 %
                   # reversed by 1 N·m with the release fixed at 0.04 s).
                   (P + "torque.offgoing_force.time_s[1]", 0.02, 0.12),
                   # Where the on-coming clutch takes over decides a kick-down's dip and flare
                   # (it made 3->2 at 30 and 50 % feasible): free, unlike the upshift family.
                   ("powertrain.shift.slip_threshold_rpm", 10, 500)]
        cal = load(os.path.join(ROOT, "data/shifts/all_shifts", cid + ".yaml"))
        ph = {p["name"]: p for p in cal["phases"]}

        def start_value(path):
            if path == "powertrain.shift.slip_threshold_rpm":
                return cal["slip_threshold_rpm"]
            rest = path[len(P):]
            phase, key = rest.split(".", 1)
            if key == "duration_s":
                return ph[phase]["duration_s"]
            prof, arr = key.split(".")
            name, idx = arr[:-1].split("[")
            return ph[phase][prof][name][int(idx)]

        def ref(key, floor):
            return max(m.get(key, floor), floor)

        heat = [on] if kind != "kickdown" else [on, off]
        lines = [f"# GENERATED by docs/scripts/gen_all_shifts.py ({self.plan_path}): do not edit, rerun it.",
                 f"# {cid}: the 1->2 problem family (upshift_1_2_slope_a.yaml, downshift_2_1_power_off.yaml):",
                 "# each objective term is weight * metric / reference, the references being the starting",
                 "# calibration's metrics (the start scores 1 per term); bounds 0.4-1.8 x the start values.",
                 f"name: {cid}", f"scenario: ../../scenarios/all_shifts/{cid}.yaml", "variables:"]
        if derivation:
            lines[4:4] = ["# Kick-down limits (all_shifts_plan.yaml kickdown_limits, gen_all_shifts.py limits()):",
                          "# shift time and output-torque dip derived from this operating point: " + derivation + "."]
        for path, lo, hi in var:
            v0 = start_value(path)
            if lo is None:
                lo, hi = 0.4 * v0, 1.8 * v0
                lo, hi = min(lo, hi), max(lo, hi)
            lo = min(lo, v0)
            hi = max(hi, v0)
            lines += [f'  - parameter: "{path}"', f"    lower: {fmt(lo)}", f"    upper: {fmt(hi)}"]
        lines += ["objective:",
                  f"  - {{metric: shift.shift_time_s, reference: {fmt(ref('shift.shift_time_s', 0.05))}, weight: 1}}",
                  f"  - {{metric: shift.jerk_rms_m_s3, reference: {fmt(ref('shift.jerk_rms_m_s3', 1.0))}, weight: 1}}"]
        for c in heat:
            lines.append(f"  - {{metric: shift.friction_energy.{c}_J, reference: "
                         f"{fmt(ref(f'shift.friction_energy.{c}_J', 10.0))}, weight: {fmt(1.0 / len(heat))}}}")
        lines += ["constraints:",
                  f"  - {{metric: shift.shift_time_s, max: {fmt(L['shift_time_s'])}}}   # the shift completes in time",
                  f"  - {{metric: shift.peak_current_A, max: {fmt(L['peak_current_A'])}}}   # A, I_max of the hardware",
                  f"  - {{metric: shift.output_torque_dip_Nm, max: {L['output_torque_dip_Nm']:g}}}",
                  f"  - {{metric: shift.engine_flare_rpm, max: {fmt(L['engine_flare_rpm'])}}}",
                  f"  - {{metric: shift.tie_up_torque_Nm, max: {fmt(L['tie_up_torque_Nm'])}}}",
                  f"  - {{metric: shift.oncoming_peak_F_n_N, max: {fmt(L['oncoming_peak_F_n_N'])}}}",
                  f"  - {{metric: final.{on}_held, min: 1}}   # the new gear holds: no break-away after the lock",
                  "# No solver section: the default, solver auto (optim/README.md), with its default budget."]
        with open(os.path.join(ROOT, "data/optim/all_shifts", cid + ".yaml"), "w") as f:
            f.write("\n".join(lines) + "\n")

    def write_starts(self):
        """data/layouts/all_shifts_starts.yaml: what each starting calibration does (the
        scenario test checks every entry against a fresh simulation)."""
        lines = ["# GENERATED by docs/scripts/gen_all_shifts.py: what each starting calibration of",
                 "# data/shifts/all_shifts/ does in its scenario (data/scenarios/all_shifts/). locks: the",
                 "# on-coming clutch locks within the time limit; holds: still locked at the end of the run;",
                 "# over_limits: the problem's constraints the start violates (the optimiser starts there).",
                 "# tests/app/all_shifts_scenarios_test.cc re-simulates every entry and checks it.",
                 "starts:"]
        for cid, fac, ok, m, on, off, holds, over in self.report:
            lines.append(f"  - {{name: {cid}, locks: {str(m.get('shift.completed', 0) > 0.5).lower()}, "
                         f"holds: {str(holds).lower()}, over_limits: [{', '.join(over)}]}}")
        with open(os.path.join(ROOT, "data/layouts/all_shifts_starts.yaml"), "w") as f:
            f.write("\n".join(lines) + "\n")

    def write_batch(self, cases):
        lines = ["# GENERATED by docs/scripts/gen_all_shifts.py from data/layouts/all_shifts_plan.yaml:",
                 "# do not edit, rerun it. Every single-step shift of the 6T40 with the all-wedge layout",
                 "# (data/layouts/6t40_wedge.yaml): power-on upshifts 1->2 ... 5->6 and the kick-downs",
                 "# 3->2, 2->1 at 15, 30 and 50 % throttle, the power-off downshifts 6->5 ... 2->1 at 0 %.",
                 "# `wedgeshift optimise all_shifts.yaml` writes DIR/<problem>/ for each, DIR/calibration.dcm",
                 "# (every calibration, and per shift one KENNFELD per quantity over throttle),",
                 "# DIR/report.html and DIR/summary.json (one row per problem; the infeasible ones and why).",
                 "name: all_shifts", "problems:"]
        for cid, group, th in cases:
            lines.append(f"  - {{file: all_shifts/{cid}.yaml, map: {group}, throttle_pct: {th:g}}}")
        with open(os.path.join(ROOT, "data/optim/all_shifts.yaml"), "w") as f:
            f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tool", default=os.path.join(ROOT, "build/app/wedgeshift"))
    ap.add_argument("--plan", default=os.path.join(ROOT, "data/layouts/all_shifts_plan.yaml"))
    ap.add_argument("--only", default="", help="generate only the case ids containing this text")
    ap.add_argument("--verbose", action="store_true", help="print every factor tried")
    ap.add_argument("--no-batch", action="store_true", help="do not rewrite data/optim/all_shifts.yaml")
    a = ap.parse_args()
    g = Generator(Tool(os.path.abspath(a.tool)), os.path.abspath(a.plan))
    g.verbose = a.verbose
    cases = []
    with tempfile.TemporaryDirectory(prefix="gen_all_shifts_") as tmp:
        for s in g.plan["shifts"]:
            for th in s["throttle_pct"]:
                cid = g.case_id(s, th)
                # The map's DCM labels must differ from every problem's (optimise_batch.cc).
                group = (f"downshift_{s['from_gear']}_{s['to_gear']}" if s["kind"] == "power_off"
                         else f"{s['kind']}_{s['from_gear']}_{s['to_gear']}")
                cases.append((cid, group, th))
                if a.only and a.only not in cid:
                    continue
                g.run_case(s, th, tmp)
    if not a.no_batch:
        g.write_batch(cases)
    if not a.only:
        g.write_starts()
    bad = [r[0] for r in g.report if not r[2]]
    if bad:
        print("starting calibration outside the problem's limits: " + ", ".join(bad))


if __name__ == "__main__":
    main()
