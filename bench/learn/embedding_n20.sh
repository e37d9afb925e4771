#!/usr/bin/env bash
# The paper's Table "difembed" at N = 20 on this machine: the learned dispatcher trained with d_h = 64, 128 and
# 256 on the same labels (bench/learn/labels.sh 20, training and validation sets), the same seed and the same
# budget (EPOCHS epochs of batch 32; the paper: 100 epochs on a GPU), then evaluated by the campaign
# experiments/embedding-small.json (nctd experiment; the table: nctd experiment report embedding-small.db).
# Every step resumes: finished labels are kept, a training continues from last.pt, the campaign from its
# database. Two trainings run at once (one LibTorch thread each).
# Usage: bench/learn/embedding_n20.sh [EPOCHS=4] [NCTD=build/nctd] [LABELS=out/labels] [RUNS=out/embed]
set -euo pipefail
epochs=${1:-4}
nctd=${2:-build/nctd}
labels=${3:-out/labels}
runs=${4:-out/embed}
NCTD_LABELS_TRAIN_ONLY=1 bash "$(dirname "$0")/labels.sh" 20 "$labels" "$nctd" 2
mkdir -p "$runs"
train() {  # d_h
  "$nctd" train "$labels/train-maebashi-sim-20.jsonl" "$labels/train-uniform-20.jsonl" \
    --valid "$labels/valid-maebashi-sim-20.jsonl" --dir "$runs/d$1" \
    --d-h "$1" --layers 3 --heads 8 --batch 32 --lr 1e-4 --seed 1 --threads 1 --epochs "$epochs" \
    > "$runs/d$1.log" 2>&1
}
# The widest (slowest) first beside the two others in turn.
train 256 & wide=$!
train 64
train 128
wait "$wide"
"$nctd" experiment "$(dirname "$0")/../../experiments/embedding-small.json" --jobs 2 --db "$runs/embedding-small.db"
"$nctd" experiment report "$runs/embedding-small.db"
