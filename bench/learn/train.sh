#!/usr/bin/env bash
# Training run for N = 20, 30 or 50 on the labels of bench/learn/labels.sh N, with the paper's settings
# (d_h 128, L = 3, 8 heads, Adam lr 1e-4, batch 32). bench/learn/train_n20.sh is the shipped N = 20 run's.
# Resumable: rerun to continue (the curve continues exactly); more EPOCHS extend a finished run.
# Usage: bench/learn/train.sh N [LABELS=out/labels] [RUN=out/train/maebashi-sim-N-d128] [NCTD=build/nctd] [EPOCHS=30]
set -euo pipefail
n=${1:?usage: train.sh N [LABELS] [RUN] [NCTD] [EPOCHS]}
labels=${2:-out/labels}
run=${3:-out/train/maebashi-sim-$n-d128}
nctd=${4:-build/nctd}
epochs=${5:-30}
"$nctd" train "$labels/train-maebashi-sim-$n.jsonl" "$labels/train-uniform-$n.jsonl" \
  --valid "$labels/valid-maebashi-sim-$n.jsonl" --dir "$run" \
  --d-h 128 --layers 3 --heads 8 --batch 32 --lr 1e-4 --seed 1 --threads 1 --epochs "$epochs"
