#!/bin/bash
# Manual reliability check of `wedgeshift optimise` (issue 21 §1, "What must show"): not a
# ctest (it runs for minutes and its kill moments are random). From the repository root:
#
#   tests/manual/optimise_kill_check.sh build/app/wedgeshift [KILLS=20] [TEARS=5] [WRITERS=20]
#   SOLVER=auto tests/manual/optimise_kill_check.sh ...   # the default solver (no --solver flag)
#
# 1. KILLS runs killed (SIGKILL) at a random moment (uniform in the first 60 % of the reference
#    run, mostly inside the evaluations), each then rerun to the end: the rerun's
#    calibration.yaml and summary.json "after" must equal the uninterrupted run's bit for bit.
#    Every round starts empty; odd rounds are killed twice (the second kill hits a run that
#    resumed from the first one's cache).
# 2. TEARS runs under `ulimit -f` of 2..12 KiB (writes fail part-way, as on a full disk), each
#    then rerun without the limit: the same comparison.
# 3. WRITERS rounds of two runs started together into one folder: one must be refused
#    ("another run is writing this folder"), the folder must be the reference's.
# Prints one line per round and the counts; exit 0 when every round matched.
set -u
cli=$(realpath "$1")
kills=${2:-20}
tears=${3:-5}
writers=${4:-20}
work=$(mktemp -d /tmp/wedgeshift_kill_check.XXXXXX)
# SOLVER: an NLopt algorithm with a 150-evaluation cap (default nlopt:LN_COBYLA), or `auto`: the
# problem file's own solver (no `solver:` section: the default global-then-local search, whose
# stages run on both threads), uncapped.
solver=${SOLVER:-nlopt:LN_COBYLA}
if [ "$solver" = auto ]; then
  args="optimise data/optim/upshift_1_2_slope_a.yaml --jobs 2"
else
  args="optimise data/optim/upshift_1_2_slope_a.yaml --solver $solver --max-evaluations 150 --jobs 2"
fi

same() {  # same DIR: DIR's answer is the reference's
  cmp -s "$work/ref/calibration.yaml" "$1/calibration.yaml" || return 1
  python3 - "$work/ref/summary.json" "$1/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
sys.exit(0 if a["after"] == b["after"] and a["evaluations"] == b["evaluations"] else 1)
PY
}

t0=$(date +%s.%N)
$cli $args --out "$work/ref" >/dev/null 2>&1 || { echo "reference run failed"; exit 1; }
t_ref=$(python3 -c "import time; print(max(0.5, time.time() - $t0))")
echo "reference: $(python3 -c "import json; s=json.load(open('$work/ref/summary.json')); print(s['after']['objective'], s['evaluations'], 'evaluations')") in ${t_ref} s"

ok=0; bad=0
for i in $(seq 1 "$kills"); do
  rm -rf "$work/k" "$work/k.evaluations.csv"
  # Odd rounds: killed twice (the second kill hits a run resuming from the first one's cache).
  for kill in 1 $([ $((i % 2)) -eq 1 ] && echo 2); do
    delay=$(python3 -c "import random; print(round(random.uniform(0.05, 0.6 * $t_ref), 3))")
    $cli $args --out "$work/k" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
  done
  rows=$(($(wc -l < "$work/k.evaluations.csv" 2>/dev/null || echo 2) - 2))
  $cli $args --out "$work/k" > "$work/rerun.txt" 2>&1
  if same "$work/k"; then ok=$((ok + 1)); r=same; else bad=$((bad + 1)); r=DIFFERENT; fi
  echo "kill $i at ${delay} s ($rows cached rows): rerun $r ($(grep -o 'resuming from [0-9]*' "$work/rerun.txt" || echo fresh))"
done
echo "kills: $ok of $kills reruns gave the uninterrupted answer"

tok=0; tbad=0
for i in $(seq 1 "$tears"); do
  rm -rf "$work/t" "$work/t.evaluations.csv"
  kib=$(python3 -c "import random; print(random.randint(2, 12))")
  (ulimit -f "$kib"; $cli $args --out "$work/t" > "$work/torn.txt" 2>&1)
  code=$?
  $cli $args --out "$work/t" > "$work/rerun.txt" 2>&1
  if same "$work/t"; then tok=$((tok + 1)); r=same; else tbad=$((tbad + 1)); r=DIFFERENT; fi
  echo "tear $i: ulimit -f $kib KiB, exit $code ($(tail -c 160 "$work/torn.txt" | tr '\n' ' ')); rerun $r ($(grep -o '[0-9]* cache rows\? in [^ ]* failed the checksum' "$work/rerun.txt" || echo 'no row failed'))"
done
echo "tears: $tok of $tears reruns gave the uninterrupted answer"

wok=0; wbad=0
for i in $(seq 1 "$writers"); do
  rm -rf "$work/w" "$work/w.evaluations.csv"
  $cli $args --out "$work/w" > "$work/w1.txt" 2>&1 &
  p1=$!
  $cli $args --out "$work/w" > "$work/w2.txt" 2>&1 &
  p2=$!
  wait $p1; c1=$?
  wait $p2; c2=$?
  refused=$(cat "$work/w1.txt" "$work/w2.txt" | grep -c "another run is writing this folder")
  if [ $((c1 + c2)) -eq 1 ] && [ "$refused" -eq 1 ] && same "$work/w"; then
    wok=$((wok + 1)); r=ok
  else
    wbad=$((wbad + 1)); r="MIXED (exit $c1 $c2, refused $refused)"
  fi
  echo "writers $i: $r"
done
echo "two writers: $wok of $writers rounds: one refused, the folder whole"
rm -rf "$work"
[ $bad -eq 0 ] && [ $tbad -eq 0 ] && [ $wbad -eq 0 ]
