#!/usr/bin/env bash
# Label recipe of the shipped N = 20 model (models/maebashi-sim-20-d128): the paper's Table "data_table"
# proportions for N_U = 20 (5760 region days + 2592 uniform days for training), plus the 100 held-out test days
# (maebashi-sim seeds 1..100, the test set of docs/RESULTS.md) labelled with a 10 s search.
# Training seeds start at 100001, so no training day is a test day. Resumable: rerun to continue.
# Usage: bench/learn/labels_n20.sh [OUT_DIR=out/labels] [NCTD=build/nctd] [JOBS=1]
set -euo pipefail
out=${1:-out/labels}
nctd=${2:-build/nctd}
jobs=${3:-1}
mkdir -p "$out"
label() { # file, then label options; a finished file is kept
  local file=$1; shift
  [[ -f $out/$file ]] && { echo "have $out/$file"; return; }
  "$nctd" label "$@" --jobs "$jobs" -o "$out/$file"
}
# Training labels: 1000 search iterations (deterministic; on 20 test days within 0.09% of a 5 s search).
label train-maebashi-sim-20.jsonl --family maebashi-sim -n 20 --count 5760 --seed 100001 --max-iterations 1000
label train-uniform-20.jsonl --family uniform -n 20 --count 2592 --seed 100001 --max-iterations 1000
# Validation labels for the per-epoch pass (held out from training and from the test days).
label valid-maebashi-sim-20.jsonl --family maebashi-sim -n 20 --count 100 --seed 900001 --max-iterations 1000
# Test labels: the held-out days, 10 s search each.
label test-maebashi-sim-20.jsonl --family maebashi-sim -n 20 --count 100 --seed 1 --time-limit 10
