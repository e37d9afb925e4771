#!/usr/bin/env bash
# Proven-optimal label sets (issue 33): every day labelled by the exact method (route enumeration + set
# partitioning, docs/EXACT.md), routes in the canonical first-pickup order (docs/LABELS.md). A day that exact does
# not prove within --time-limit keeps the best plan found (status "feasible"); the summary line and each record's
# status say how many are proven. Sets, for N users:
#   valid-multi-N        200 validation days: 50 each of maebashi-sim, sakai-sim, clustered, uniform (seeds 900001..)
#   train-maebashi-sim-N the region days (the paper's "real" row; maebashi-sim stands in for Gunma), seeds 100001..
#   train-sakai-sim-N    the second region, seeds 100001..
#   train-clustered-N    clustered days (AMDKD's cluster distribution), paper fleet, seeds 100001..
#   train-clustered-N-tight  clustered days with one vehicle fewer than the paper's table, seeds 200001..
#   train-uniform-N      uniform days (the paper's "synthetic" row), seeds 100001..
# (Region and uniform days with one vehicle fewer are often infeasible: the generator gives up on some seeds, e.g.
# uniform-20-200007 with 4 vehicles, and a set cannot skip a seed; so only clustered days are made tight.)
# The multi-region model trains on all of them; the region row on train-maebashi-sim-N; the synthetic row on
# train-uniform-N. Test days (seeds 1..) are never training days. Resumable: rerun the same command to continue
# (finished sets are kept, a set's journal resumes).
# Usage: bench/learn/labels_exact.sh N [OUT_DIR=out/labels-exact] [NCTD=build/nctd]
set -euo pipefail
n=${1:?usage: labels_exact.sh N [OUT_DIR] [NCTD]}
out=${2:-out/labels-exact}
nctd=${3:-build/nctd}
case $n in
  20) region=2000 other=1500 tight=500 vehicles=5 limit=30 ;;
  30) region=2000 other=1500 tight=500 vehicles=7 limit=60 ;;
  50) region=1000 other=750 tight=250 vehicles=12 limit=120 ;;
  *) echo "labels_exact.sh: N must be 20, 30 or 50 (the paper's sizes)" >&2; exit 2 ;;
esac
mkdir -p "$out"
label() { # file, then label options; a finished file is kept
  local file=$1; shift
  [[ -f $out/$file ]] && { echo "have $out/$file"; return; }
  echo "$(date -u +%FT%TZ) labelling $out/$file"
  "$nctd" label "$@" -n "$n" --labeller exact --search-time 0.2 --time-limit "$limit" --jobs 1 -o "$out/$file"
}
for fam in maebashi-sim sakai-sim clustered uniform; do
  label "valid-$fam-$n.jsonl" --family "$fam" --count 50 --seed 900001
done
label "train-maebashi-sim-$n.jsonl" --family maebashi-sim --count "$region" --seed 100001
label "train-sakai-sim-$n.jsonl" --family sakai-sim --count "$region" --seed 100001
label "train-clustered-$n.jsonl" --family clustered --count "$other" --seed 100001
label "train-uniform-$n.jsonl" --family uniform --count "$other" --seed 100001
label "train-clustered-$n-tight.jsonl" --family clustered --count "$tight" --seed 200001 --vehicles $((vehicles - 1))
echo "$(date -u +%FT%TZ) done"
