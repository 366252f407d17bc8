#!/bin/bash
# The cost ratio of docs/gradients.md ("Cost"): per round the plain run of the 1→2 shift and its
# 10-parameter exact gradient back to back (min of 3 Google Benchmark repetitions each), then the
# median, quartiles and extremes of the per-round ratios. Rounds, because a shared VM's speed
# drifts by tens of per cent between minutes, which a single run of each would mix in.
#   usage: docs/scripts/gradient_cost_rounds.sh [build/tests/wedgeshift_bench] [rounds]
set -euo pipefail
BIN=${1:-build/tests/wedgeshift_bench}
R=${2:-12}
best() {  # min CPU time (ms) of 3 repetitions of one benchmark
  "$BIN" --benchmark_filter="$1" --benchmark_repetitions=3 2>/dev/null |
    awk -v n="$1" '$1 == n {print $4}' | sort -g | head -1
}
for r in $(seq "$R"); do
  echo "$(best BM_ShiftGradientPlain/7) $(best BM_ShiftGradientExact10/7)"
done | python3 -c "
import statistics as st, sys
rows = [tuple(map(float, l.split())) for l in sys.stdin if l.strip()]
r = sorted(e / p for p, e in rows)
P = sorted(p for p, _ in rows); E = sorted(e for _, e in rows)
q = lambda a, f: a[int(f * (len(a) - 1))]
print('rounds %d  plain ms: min %.2f median %.2f  exact ms: min %.2f median %.2f' % (len(rows), P[0], st.median(P), E[0], st.median(E)))
print('ratio: min %.2f  q1 %.2f  median %.2f  q3 %.2f  max %.2f  ratio of the minima %.2f' % (r[0], q(r, .25), st.median(r), q(r, .75), r[-1], E[0] / P[0]))
"
