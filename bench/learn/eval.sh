#!/usr/bin/env bash
# The held-out evaluation of a trained model (docs/results/search.md, "Learned dispatcher"): bench_model_eval on the
# test days of bench/learn/labels.sh (their labels: a 10 s search each), Algorithm 1 best of 5 runs, and
# model + POLISH s of search against the search alone for the same wall clock. Writes the report and a per-day
# CSV next to the model's name under OUT.
# Usage: bench/learn/eval.sh MODEL TEST_LABELS [OUT=out/eval] [POLISH=0.5] [BUILD=build]
set -euo pipefail
model=$1
labels=$2
out=${3:-out/eval}
polish=${4:-0.5}
build=${5:-build}
mkdir -p "$out"
name=$(basename "$model" .pt)-$(basename "$labels" .jsonl)
echo "command: $0 $*" | tee "$out/$name.txt"
"$build/bench/bench_model_eval" "$model" "$labels" --runs 5 --polish "$polish" --threads 1 --csv "$out/$name.csv" \
  | tee -a "$out/$name.txt"
