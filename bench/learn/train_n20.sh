#!/usr/bin/env bash
# Training run of the shipped N = 20 model (models/maebashi-sim-20-d128), on the labels of
# bench/learn/labels.sh 20: d_h 128, L = 3, 8 heads, Adam lr 1e-4, batch 32 (the paper's settings).
# Resumable: rerun to continue (the curve continues exactly); more --epochs extend a finished run.
# Usage: bench/learn/train_n20.sh [LABELS=out/labels] [RUN=out/train/maebashi-sim-20-d128] [NCTD=build/nctd] [EPOCHS=30]
set -euo pipefail
labels=${1:-out/labels}
run=${2:-out/train/maebashi-sim-20-d128}
nctd=${3:-build/nctd}
epochs=${4:-30}
"$nctd" train "$labels/train-maebashi-sim-20.jsonl" "$labels/train-uniform-20.jsonl" \
  --valid "$labels/valid-maebashi-sim-20.jsonl" --dir "$run" \
  --d-h 128 --layers 3 --heads 8 --batch 32 --lr 1e-4 --seed 1 --threads 1 --epochs "$epochs"
