#!/usr/bin/env bash
# MILP benchmark (issue 3): CBC on maebashi-sim days, N = 10, 15, 20, five
# instances each (seeds 1..5), with and without the insertion warm start.
# N = 10, 15: one 60 s run per instance and setting; N = 20: one 300 s run
# with the state at 60 s and at 300 s. Worst case ~70 min on one core.
#
#   bench/milp/run_benchmark.sh [OUT_DIR]          full run
#   SMOKE=1 bench/milp/run_benchmark.sh [OUT_DIR]  N = 10, 1 instance, 10 s
#
# BUILD_DIR (default build-milp) is configured and bench_milp built there.
# Output: OUT_DIR/milp_N<n>.csv (columns: see bench/bench_milp.cpp) and a
# markdown summary OUT_DIR/summary.md; progress logs on stderr.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-milp}"
OUT_DIR="${1:-$ROOT/out/milp}"  # out/ is git-ignored
mkdir -p "$OUT_DIR"

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j2 --target bench_milp >/dev/null
BIN="$BUILD_DIR/bench/bench_milp"
[ -x "$BIN" ] || BIN="$BUILD_DIR/bench_milp"

echo "machine: $(uname -n), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" \
  > "$OUT_DIR/machine.txt"

run() {  # users instances checkpoints
  local n=$1 count=$2 cps=$3
  echo "== N=$n, $count instances, checkpoints $cps s" >&2
  "$BIN" --family maebashi-sim --users "$n" --instances "$count" --first-seed 1 \
         --checkpoints "$cps" --warm both --threads 1 > "$OUT_DIR/milp_N$n.csv"
}

if [ "${SMOKE:-0}" = 1 ]; then
  run 10 1 10
else
  run 10 5 60
  run 15 5 60
  run 20 5 60,300
fi

# Summary: mean over instances per N, warm start and checkpoint.
{
  echo "| N | warm start | checkpoint s | optimal | mean time to optimum s (solved) | mean objective | mean bound | mean gap % | mean LP bound |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for f in "$OUT_DIR"/milp_N*.csv; do
    awk -F, 'NR > 1 {
      key = $2 "|" ($4 ? "yes" : "no") "|" $5
      n[key]++; if ($6 == "optimal") { opt[key]++; t[key] += $7 }
      if ($8 != "") { o[key] += $8; no[key]++ }
      b[key] += $9; if ($10 != "") { g[key] += $10; ng[key]++ }; lp[key] += $11
    } END {
      for (k in n) {
        split(k, p, "|")
        printf "| %s | %s | %s | %d/%d | %s | %s | %.3f | %s | %.3f |\n", p[1], p[2], p[3], opt[k], n[k],
          opt[k] ? sprintf("%.1f", t[k] / opt[k]) : "-", no[k] ? sprintf("%.3f", o[k] / no[k]) : "-",
          b[k] / n[k], ng[k] ? sprintf("%.2f", 100 * g[k] / ng[k]) : "-", lp[k] / n[k]
      }
    }' "$f" | sort -t'|' -k2,2n -k3,3 -k4,4n
  done
} > "$OUT_DIR/summary.md"
cat "$OUT_DIR/summary.md"
