#!/bin/sh
# Issue 22: re-measures the reference objectives of the calibration benchmark
# (data/optim/benchmark/references.csv) on the current tree. Rerun it whenever the model's
# metrics change (the physics issue moves them), then paste the printed CSV into references.csv.
#
# usage: docs/scripts/optim_references.sh BUILD_DIR [SCALE]     (from the source tree)
#   SCALE (default 1) multiplies the long run's budget (the 15 % and 30 % dyno problems get a
#   quarter of it: about 16 ms CPU per simulation against 6 ms).
#
# Per problem, the reference is the best feasible objective of
#   1. a long global run of the project's own strategy: `optimise --solver auto` with
#      SAMPLES = 100 per variable space-filling points and 8 basins raced, the finalists (3 since session 9)
#      restarted and polished by Ipopt within 1500 evaluations each (at most about
#      100 n + 8 x 1500 simulations; session 8 took 720-2350), and
#   2. SciPy's differential evolution through `wedgeshift simulate --set` on the same problem
#      file (/work/shared/tools/peer_problem.py, popsize 8, 3000 evaluations, 2 workers), whose
#      objective is also written as de_3000_objective (the issue's "no worse than a
#      3000-evaluation differential evolution"). Needs /usr/bin/python3 with python3-scipy.
#      The peer takes no operating_points: for upshift_1_2_30pct (one point, throttle 30)
#      session 8 passed the point's `set` as one more --set (a local copy of the peer); the
#      DE column of that row is nan here otherwise.
#   and, by hand: the default run itself where it is better (upshift_1_2_30pct in session 8:
#   its Ipopt stage beat both long runs; references.csv says which run each row comes from).
# Wall time on the shared 2-core machine: minutes per 1->2/5->6 problem, more for the 15 %
# and 30 % dyno problems (0.1 s per simulation).
set -eu
BUILD=${1:?usage: optim_references.sh BUILD_DIR [SCALE]}
SCALE=${2:-1}
EXE=$BUILD/app/wedgeshift
[ -x "$EXE" ] || EXE=$BUILD/wedgeshift
PEER=${PEER:-/work/shared/tools/peer_problem.py}
OUT=${OUT:-runs/optim_references}
mkdir -p "$OUT"
echo "problem,reference_objective,de_3000_objective,auto_long_objective,auto_long_evaluations,method"
for P in data/optim/upshift_1_2_slope_a.yaml data/optim/upshift_5_6.yaml \
         data/optim/downshift_2_1_power_off.yaml data/optim/upshift_1_2_15pct.yaml \
         data/optim/upshift_1_2_30pct.yaml \
         data/optim/benchmark/upshift_1_2_full.yaml data/optim/benchmark/upshift_5_6_full.yaml; do
  name=$(basename "$P" .yaml)
  n=$(grep -c "parameter:" "$P")
  s=$SCALE
  case $name in *15pct*|*30pct*) s=$(python3 -c "print(max(1, int($SCALE * 0.25 * 4)) / 4)");; esac
  samples=$(python3 -c "print(int(100 * $n * $s))")
  evals=$(python3 -c "print(int(1500 * $s))")
  "$EXE" optimise "$P" --solver auto --samples "$samples" --starts 8 --max-evaluations "$evals" \
      --jobs 2 --fresh --out "$OUT/$name" > "$OUT/$name.log" 2>&1 || true
  auto=$(python3 -c "import json;s=json.load(open('$OUT/$name/summary.json'));print(s['after']['objective'] if s['feasible'] else 'nan', s['evaluations'])")
  de=$(/usr/bin/python3 "$PEER" "$EXE" "$P" de 3000 2 2>/dev/null | python3 -c "import json,sys;d=json.loads(sys.stdin.read());print(d['objective_best'] if d['objective_best'] is not None else 'nan')" || echo nan)
  set -- $auto
  ref=$(python3 -c "import math;v=[x for x in (float('$1'),float('$de')) if not math.isnan(x)];print(min(v) if v else 'nan')")
  echo "$P,$ref,$de,$1,$2,min(auto ${samples} samples + 8x${evals}; scipy DE 3000)"
done
