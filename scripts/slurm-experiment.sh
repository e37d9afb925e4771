#!/usr/bin/env bash
# A Slurm job array for `nctd experiment` (docs/EXPERIMENTS.md): task k of n runs shard k/n of the campaign
# into OUT/shard-k.db; afterwards `nctd experiment --merge OUT/all.db OUT/shard-*.db` joins them (the same
# cells as one machine's run). Rerunning a task resumes its shard.
#   sbatch --array=1-16 scripts/slurm-experiment.sh experiments/paper-full.json out/paper-full [NCTD=build/nctd]
#SBATCH --job-name=nctd-experiment
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
config=$1
out=$2
nctd=${3:-build/nctd}
: "${SLURM_ARRAY_TASK_ID:?run this through sbatch --array=1-N}"
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
task=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
mkdir -p "$out"
exec "$nctd" experiment "$config" --shard "$task/$count" --db "$out/shard-$task.db" --jobs 1 -q
