#!/usr/bin/env bash
# The held-out test days of issue 33: valley-sim (an invented region no training set contains, docs/GENERATORS.md),
# 100 days each at N = 20 and 30 (seeds 1..100, the paper's fleet table) with proven optima from the exact method,
# routes in the canonical order; also the paper's two test families at N = 20 and 30 with proven optima, so every
# model and method row has an optimum to be a ratio of. Resumable: rerun to continue.
# Usage: bench/learn/heldout.sh [OUT_DIR=out/labels-exact] [NCTD=build/nctd]
set -euo pipefail
out=${1:-out/labels-exact}
nctd=${2:-build/nctd}
mkdir -p "$out"
label() { # file, N, time limit, then label options; a finished file is kept
  local file=$1 n=$2 limit=$3; shift 3
  [[ -f $out/$file ]] && { echo "have $out/$file"; return; }
  echo "$(date -u +%FT%TZ) labelling $out/$file"
  "$nctd" label "$@" -n "$n" --labeller exact --search-time 1 --time-limit "$limit" --jobs 1 -o "$out/$file"
}
for n in 20 30; do
  limit=$((n == 20 ? 120 : 600))
  label "test-valley-sim-$n.jsonl" "$n" "$limit" --family valley-sim --count 100 --seed 1
  label "test-maebashi-sim-$n.jsonl" "$n" "$limit" --family maebashi-sim --count 100 --seed 1
  label "test-sakai-sim-$n.jsonl" "$n" "$limit" --family sakai-sim --count 100 --seed 1
done
echo "$(date -u +%FT%TZ) done"
