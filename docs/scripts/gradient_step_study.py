#!/usr/bin/env python3
"""Step study: exact gradients vs central finite differences for every shipped scenario."""
import json, subprocess, sys, math
W = sys.argv[1] if len(sys.argv) > 1 else "build/app/wedgeshift"
steps = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
rtol = "1e-10"
wa = "powertrain.wedge_actuators"
cases = {
 "a_shift_only_1_2": (["powertrain.wedge_actuators[0].hardware.alpha_deg", "powertrain.wedge_actuators[0].hardware.clutch.mu_k",
   "powertrain.vehicle.k_v_Nm_per_rad", "powertrain.engine.J_e_kgm2", "powertrain.vehicle.c_v_Nms_per_rad",
   "powertrain.shift.phases.inertia.oncoming_force.F_n_N[1]", "powertrain.shift.phases.inertia.oncoming_force.time_s[1]",
   "powertrain.shift.phases.end.oncoming_force.F_n_N[1]"], None),
}
def run(sc, wrt, metrics=None, extra=()):
    cmd = [W, "gradient", sc, "--wrt", ",".join(wrt), "--json", "--fd-steps", ",".join(map(str, steps)), "--set", "solver.rtol=" + rtol, "--set", "solver.atol=1e-14", "--set", "solver.max_steps=5000000"] + list(extra)
    if metrics: cmd += ["--metrics", ",".join(metrics)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(sc, "FAILED", r.stderr[:500]); return None
    import os
    os.makedirs("/tmp/ss", exist_ok=True)
    open("/tmp/ss/" + os.path.basename(sc).replace(".yaml", ".json"), "w").write(r.stdout)
    return json.loads(r.stdout)
def judge(exact, fds):
    """Compare with the FD plateau: the pair of neighbouring steps whose estimates agree best
    (large steps carry truncation error, small steps round-off and event-location noise)."""
    vals = [f for f in fds if f is not None and math.isfinite(f)]
    if len(vals) < 2: return "nofd", float("nan"), float("nan")
    if exact == 0 and all(v == 0 for v in vals): return "ok", 0.0, 0.0
    scale = max(abs(exact), 1e-300)
    i = min(range(len(vals) - 1), key=lambda k: abs(vals[k] - vals[k + 1]))
    plateau = 0.5 * (vals[i] + vals[i + 1])
    floor = abs(vals[i] - vals[i + 1]) / scale
    rel = abs(plateau - exact) / scale
    if rel <= 1e-4: return "ok", rel, floor
    if rel <= 3 * floor: return "floor", rel, floor
    return "MISS", rel, floor
if __name__ == "__main__":
    import importlib
    spec = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else {k: {"wrt": v[0]} for k, v in cases.items()}
    rows = []
    for name, c in spec.items():
        j = run("data/scenarios/%s.yaml" % name, c["wrt"], c.get("metrics"))
        if j is None: continue
        n_ok = n_norm = n_floor = n_miss = n_nd = 0
        pval = {p["path"]: abs(p["value"]) for p in j["parameters"]}
        for m in j["metrics"]:
            if not m["differentiable"]:
                n_nd += 1; print("  %s: not differentiable: %s" % (m["name"], m.get("note", ""))); continue
            norm = max(abs(m["gradient"][p]) * pval[p] for p in c["wrt"]) or 1e-300
            for p in c["wrt"]:
                ex = m["gradient"][p]
                fds = [s["gradient"][p] for s in m["finite_differences"]]
                v, rel, floor = judge(ex, fds)
                if v != "ok":
                    nrel = rel * abs(ex) * pval[p] / norm
                    if nrel <= 1e-4: v = "ok_norm"
                if v == "ok": n_ok += 1
                elif v == "ok_norm": n_norm += 1
                elif v == "floor": n_floor += 1
                else: n_miss += 1
                if v not in ("ok", "ok_norm"):
                    print("  %-8s %s d/d %s exact %.6g FD %s rel %.2g floor %.2g" % (v, m["name"], p, ex, ["%.6g" % f for f in fds], rel, floor))
        rows.append((name, len(c["wrt"]), len(j["metrics"]) - n_nd, n_ok, n_norm, n_floor, n_miss, n_nd, j["solver"]["events"]))
        print("%s: %d params, %d ok (<=1e-4), %d ok relative to the gradient norm, %d within FD floor, %d miss, %d not differentiable; %d events" % (name, len(c["wrt"]), n_ok, n_norm, n_floor, n_miss, n_nd, j["solver"]["events"]))
        sys.stdout.flush()
    print("| scenario | params | metrics | ≤ 1e-4 of the entry | ≤ 1e-4 of the gradient norm | within FD floor | miss | not differentiable (metrics) | events |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows: print("| %s | %d | %d | %d | %d | %d | %d | %d | %d |" % r)
