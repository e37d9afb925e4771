#!/usr/bin/env bash
# Label recipe of the shipped models (models/maebashi-sim-N-d128): for N = 20, 30 or 50 users, the paper's
# Table "data_table" counts of training days (uniform "synthetic" days + region days: 2592 + 5760 at N = 20,
# 2784 + 5728 at N = 30, 1792 + 2528 at N = 50; maebashi-sim stands in for the paper's Gunma records),
# 100 validation days for the per-epoch pass, and the 100 held-out test days (maebashi-sim seeds 1..100, the
# test set of docs/results/search.md) and 100 sakai-sim test days (the paper's second facility), labelled with a 10 s
# search. Training seeds start at 100001 and validation
# seeds at 900001, so no training or validation day is a test day. Training labels: 1000 search iterations
# (deterministic; on 20 N = 20 test days within 0.09% of a 5 s search). Resumable: rerun to continue.
# Usage: bench/learn/labels.sh N [OUT_DIR=out/labels] [NCTD=build/nctd] [JOBS=1]
set -euo pipefail
n=${1:?usage: labels.sh N [OUT_DIR] [NCTD] [JOBS]}
out=${2:-out/labels}
nctd=${3:-build/nctd}
jobs=${4:-1}
case $n in
  20) uniform=2592 region=5760 ;;
  30) uniform=2784 region=5728 ;;
  50) uniform=1792 region=2528 ;;
  *) echo "labels.sh: N must be 20, 30 or 50 (the paper's sizes)" >&2; exit 2 ;;
esac
mkdir -p "$out"
label() { # file, then label options; a finished file is kept
  local file=$1; shift
  [[ -f $out/$file ]] && { echo "have $out/$file"; return; }
  "$nctd" label "$@" --jobs "$jobs" -o "$out/$file"
}
label "train-maebashi-sim-$n.jsonl" --family maebashi-sim -n "$n" --count "$region" --seed 100001 --max-iterations 1000
label "train-uniform-$n.jsonl" --family uniform -n "$n" --count "$uniform" --seed 100001 --max-iterations 1000
label "valid-maebashi-sim-$n.jsonl" --family maebashi-sim -n "$n" --count 100 --seed 900001 --max-iterations 1000
# NCTD_LABELS_TRAIN_ONLY=1: the training and validation labels only (bench/learn/embedding_n20.sh).
[[ ${NCTD_LABELS_TRAIN_ONLY:-0} == 1 ]] && exit 0
label "test-maebashi-sim-$n.jsonl" --family maebashi-sim -n "$n" --count 100 --seed 1 --time-limit 10
# The second test set, like the paper's Osaka facility: sakai-sim days, never trained on.
label "test-sakai-sim-$n.jsonl" --family sakai-sim -n "$n" --count 100 --seed 1 --time-limit 10
