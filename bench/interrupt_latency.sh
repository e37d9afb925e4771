#!/usr/bin/env bash
# How fast `nctd solve` answers SIGINT (issue 7): for each method and day
# size, start a long solve, send SIGINT after DELAY seconds, and time the exit;
# print the exit code (5: interrupted with the best plan written) and the
# written plan's status. Days: maebashi-sim, seed 1, generated into OUT.
# Usage: bench/interrupt_latency.sh [OUT=out/interrupt] [NCTD=build/nctd] [DELAY=2]
set -euo pipefail
out="${1:-out/interrupt}"
nctd="${2:-build/nctd}"
delay="${3:-2}"
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) $(uname -n) $(nproc) cores; $("$nctd" --version); SIGINT after $delay s"
echo "method,users,exit,status,seconds_after_signal"
for n in 20 50; do
  day="$out/maebashi-sim-$n-0001.json"
  [ -f "$day" ] || "$nctd" generate --family maebashi-sim -n "$n" --seed 1 -o "$day" > /dev/null
  for method in search milp; do
    rm -f "$out/plan.json"
    "$nctd" solve "$day" --method "$method" --time-limit 300 -q -o "$out/plan.json" &
    pid=$!
    sleep "$delay"
    sent=$(date +%s.%N)
    kill -INT "$pid"
    code=0
    wait "$pid" || code=$?
    done_at=$(date +%s.%N)
    status=$(python3 -c "import json;print(json.load(open('$out/plan.json'))['status'])" 2>/dev/null || echo none)
    python3 -c "print('$method,$n,$code,$status,%.3f' % ($done_at - $sent))"
  done
done
