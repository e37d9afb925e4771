#!/usr/bin/env bash
# A Slurm job array for `nctd label` (docs/LABELS.md, docs/EXPERIMENTS.md): task k of n labels shard k/n
# into OUT.shard-k.jsonl (resumable through its journal); afterwards
# `nctd label --merge OUT.shard-*.jsonl -o OUT` writes the file one unsharded run writes.
#   sbatch --array=1-16 scripts/slurm-label.sh out/labels/train.jsonl build/nctd --family maebashi-sim -n 20 --count 5760
#SBATCH --job-name=nctd-label
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
out=$1
nctd=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?run this through sbatch --array=1-N}"
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
exec "$nctd" label "$@" --shard "$task/$count" -o "$out.shard-$task.jsonl" -q
