#!/usr/bin/env bash
# Training runs of the shipped N = 20 RL baselines (issue 12, docs/RL_BASELINES.md), in two chains that
# run side by side (one LibTorch thread each, `nice` so that builds keep priority):
#   chain a: am on maebashi-sim (the AM baseline and AMDKD's maebashi-sim teacher), the sakai-sim teacher,
#            then the AMDKD student (d_h 64) once the four teachers exist;
#   chain b: the uniform and clustered teachers, POMO on maebashi-sim, then am with --vehicle-penalty 0
#            (the penalty's effect on Viol.%, against chain a's first epochs).
# Every stage is an `nctd train --algo ...` run: resumable (rerun this script to continue where it stopped,
# finished stages return at once). Usage: bench/learn/rl_train_n20.sh [OUT=out/rl] [NCTD=build/nctd] [CHAINS=ab]
set -euo pipefail
out=${1:-out/rl}
nctd=${2:-build/nctd}
chains=${3:-ab}
mkdir -p "$out"
base=(-n 20 --threads 1 --seed 1 --lr 1e-4 --layers 3 --heads 8)
common=("${base[@]}" --d-h 128)
teacher() {  # family
  nice -n 19 "$nctd" train --algo am "${common[@]}" --family "$1" --steps 200 --batch 32 --epochs 4 \
    --vehicle-penalty 20 --dir "$out/teacher-$1" >> "$out/teacher-$1.log" 2>&1
}
chain_a() {
  nice -n 19 "$nctd" train --algo am "${common[@]}" --family maebashi-sim --steps 250 --batch 32 --epochs 12 --vehicle-penalty 20 \
    --dir "$out/am-maebashi-sim-20" >> "$out/am-maebashi-sim-20.log" 2>&1
  teacher sakai-sim
  while [ ! -f "$out/teacher-uniform/best.pt" ] || [ ! -f "$out/teacher-clustered/best.pt" ] \
    || ! grep -q "^4," "$out/teacher-clustered/curve.csv" 2>/dev/null; do sleep 30; done
  nice -n 19 "$nctd" train --algo amdkd "${base[@]}" --family maebashi-sim --d-h 64 --steps 200 --batch 32 --epochs 8 \
    --vehicle-penalty 20 --rl-weight 0.5 \
    --teacher "$out/am-maebashi-sim-20/best.pt" --teacher "$out/teacher-sakai-sim/best.pt" \
    --teacher "$out/teacher-uniform/best.pt" --teacher "$out/teacher-clustered/best.pt" \
    --dir "$out/amdkd-maebashi-sim-20" >> "$out/amdkd-maebashi-sim-20.log" 2>&1
}
chain_b() {
  teacher uniform
  teacher clustered
  nice -n 19 "$nctd" train --algo pomo "${common[@]}" --family maebashi-sim --steps 100 --batch 8 --epochs 8 \
    --dir "$out/pomo-maebashi-sim-20" >> "$out/pomo-maebashi-sim-20.log" 2>&1
  nice -n 19 "$nctd" train --algo am "${common[@]}" --family maebashi-sim --steps 250 --batch 32 --epochs 4 --vehicle-penalty 0 \
    --dir "$out/am-penalty0-maebashi-sim-20" >> "$out/am-penalty0-maebashi-sim-20.log" 2>&1
}
echo "command: $0 $* ($(date -u +%FT%TZ), $(git rev-parse --short HEAD 2>/dev/null || echo '?'))" >> "$out/runs.log"
pids=()
[[ $chains == *a* ]] && { chain_a & pids+=($!); }
[[ $chains == *b* ]] && { chain_b & pids+=($!); }
wait "${pids[@]}"
