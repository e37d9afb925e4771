#!/usr/bin/env bash
# Time-limit overrun of every method through `nctd solve` (issue 7): for each
# method, day size and limit, the wall clock of the whole process (instance
# loading included) and solve()'s own runtime_ms, and their excess over the
# limit. Days: maebashi-sim, seed 1, generated into OUT.
# Usage: bench/time_limit_overrun.sh [OUT=out/overrun] [NCTD=build/nctd]
set -euo pipefail
out="${1:-out/overrun}"
nctd="${2:-build/nctd}"
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) $(uname -n) $(nproc) cores; $("$nctd" --version)"
echo "method,users,limit_s,status,process_s,solve_s,process_over_s"
for n in 20 50; do
  day="$out/maebashi-sim-$n-0001.json"
  [ -f "$day" ] || "$nctd" generate --family maebashi-sim -n "$n" --seed 1 -o "$day" > /dev/null
  for method in search milp insertion; do
    limits="0 1 3 10"
    [ "$method" = insertion ] && limits="-"
    for limit in $limits; do
      args=(solve "$day" --method "$method" -q -o "$out/plan.json")
      [ "$limit" != "-" ] && args+=(--time-limit "$limit")
      start=$(date +%s.%N)
      code=0
      "$nctd" "${args[@]}" || code=$?
      end=$(date +%s.%N)
      status=$(python3 -c "import json;print(json.load(open('$out/plan.json'))['status'])" 2>/dev/null || echo "exit$code")
      solve_s=$(python3 -c "import json;print('%.3f'%(json.load(open('$out/plan.json'))['runtime_ms']/1000))" 2>/dev/null || echo nan)
      python3 - "$method" "$n" "$limit" "$status" "$start" "$end" "$solve_s" <<'PY'
import sys
m, n, limit, status, start, end, solve_s = sys.argv[1:]
wall = float(end) - float(start)
over = wall - float(limit) if limit != "-" else float("nan")
print(f"{m},{n},{limit},{status},{wall:.3f},{solve_s},{over:.3f}")
PY
      rm -f "$out/plan.json"
    done
  done
done
