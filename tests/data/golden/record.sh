#!/usr/bin/env bash
# Re-records the golden plans (tests/golden/test_golden.cpp) with build/nctd.
# Only after the change in every plan has been explained in docs/results/search.md or docs/results/hgs.md.
set -euo pipefail
cd "$(dirname "$0")"
nctd=../../../build/nctd
for day in maebashi-sim-20-0007 sakai-sim-30-0003 uniform-50-0005; do
  for seed in 1 2; do
    for method in search hgs; do
      "$nctd" solve "$day.json" --method "$method" --max-iterations 400 --time-limit 600 --seed "$seed" -q -o "$day.$method-seed$seed.plan.json"
    done
  done
  "$nctd" solve "$day.json" --method insertion -q -o "$day.insertion.plan.json"
done
