#!/usr/bin/env bash
# City-wide days through the CLI (issue 16, "Scale"): for each N, `nctd generate` (a region family: beyond its
# pool, fresh homes; vehicles N / 4), `nctd solve` (search, the time limit given) and `nctd evaluate` of the plan,
# each timed with its peak resident memory (GNU time). bench/bench_scale.cpp splits the same work by stage.
# Usage: bench/scale_cli.sh NCTD "200 1000 5000" SECONDS [family=maebashi-sim]
set -euo pipefail
nctd=$1 sizes=$2 seconds=$3 family=${4:-maebashi-sim}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# bench/scale_cli.sh $nctd \"$sizes\" $seconds $family"
echo "# $(date -u +%FT%TZ) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "N,vehicles,step,wall_s,peak_rss_mib,note"
for n in $sizes; do
  v=$((n / 4))
  measure() {  # step note command...
    local step=$1 note=$2; shift 2
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" > "$work/out" 2>&1 || true
    read -r wall kb < "$work/time"
    echo "$n,$v,$step,$wall,$(awk -v k="$kb" 'BEGIN{printf "%.1f", k / 1024}'),$note"
  }
  measure generate "" "$nctd" generate --family "$family" -n "$n" --vehicles "$v" --seed 1 -o "$work/day.json"
  echo "$n,$v,day_file,,,$(stat -c %s "$work/day.json") bytes"
  measure solve "time-limit $seconds" "$nctd" solve "$work/day.json" --time-limit "$seconds" --seed 1 -q -o "$work/plan.json"
  measure evaluate "$(grep -o '"weighted": [0-9.]*' "$work/plan.json" | head -1)" \
    "$nctd" evaluate "$work/day.json" "$work/plan.json" -q
done
