#!/usr/bin/env bash
# Training runs of issue 33 on the proven-optimal labels of bench/learn/labels_exact.sh N (canonical route order):
#   multi      the multi-region model meant for a city it never saw: maebashi-sim + sakai-sim + clustered +
#              uniform days, paper fleets and one vehicle fewer (clustered); validation on 50 days of each
#   region     the paper's "real" row: maebashi-sim days only (validated on maebashi-sim)
#   synthetic  the paper's "synthetic" row: uniform days only (validated on uniform)
# All with every user's incompatibilities (--inc-all) and the fleet-aware state (--fleet-context); d_h 128, L = 3,
# 8 heads, Adam lr 1e-4, batch 32 (the paper's settings), one LibTorch thread, seed 1.
# Resumable: rerun to continue (the curve continues exactly); more epochs extend it.
# Usage: bench/learn/train_exact.sh KIND N [LABELS=out/labels-exact] [RUN=out/train/KIND-N-exact] [NCTD=build/nctd]
#        [EPOCHS=100]
set -euo pipefail
kind=${1:?usage: train_exact.sh multi|region|synthetic N [LABELS] [RUN] [NCTD] [EPOCHS]}
n=${2:?N}
labels=${3:-out/labels-exact}
run=${4:-out/train/$kind-$n-exact}
nctd=${5:-build/nctd}
epochs=${6:-100}
case $kind in
  multi)
    train=("$labels/train-maebashi-sim-$n.jsonl" "$labels/train-sakai-sim-$n.jsonl" "$labels/train-clustered-$n.jsonl"
           "$labels/train-uniform-$n.jsonl" "$labels/train-clustered-$n-tight.jsonl")
    valid=(--valid "$labels/valid-maebashi-sim-$n.jsonl" --valid "$labels/valid-sakai-sim-$n.jsonl"
           --valid "$labels/valid-clustered-$n.jsonl" --valid "$labels/valid-uniform-$n.jsonl") ;;
  region) train=("$labels/train-maebashi-sim-$n.jsonl") valid=(--valid "$labels/valid-maebashi-sim-$n.jsonl") ;;
  synthetic) train=("$labels/train-uniform-$n.jsonl") valid=(--valid "$labels/valid-uniform-$n.jsonl") ;;
  *) echo "train_exact.sh: KIND is multi, region or synthetic" >&2; exit 2 ;;
esac
"$nctd" train "${train[@]}" "${valid[@]}" --dir "$run" --inc-all --fleet-context \
  --d-h 128 --layers 3 --heads 8 --batch 32 --lr 1e-4 --seed 1 --threads 1 --epochs "$epochs"
