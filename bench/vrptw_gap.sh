#!/usr/bin/env bash
# The gap to best-known values on VRPTW benchmark files (docs/VRPTW.md): each
# file of DIR imported (Solomon text layout), solved by each method at each
# time limit (seed 1; methods interleaved per file, so they see the same
# load), the plan's total distance and vehicles compared with the best-known
# row of BKS.csv (set,instance,vehicles,bks,convention). One CSV row per
# file, limit and method on stdout; how it ran on the first lines.
#
# Usage: bench/vrptw_gap.sh NCTD DIR BKS.csv "10 60" [DISTANCES] [OBJECTIVE]
#   DISTANCES: dimacs (default: truncated to one decimal, the convention of
#   most distance-only values), exact or file; OBJECTIVE: distance (default)
#   or vehicles-distance (fewer vehicles first: SINTEF's hierarchical values).
#   NCTD_METHODS: the methods (default "search"), e.g. NCTD_METHODS="search hgs hgs+threads=2"
#   (a method's options after +, name=value). The method "peer" runs another solver, side by side
#   on the same file and budget: NCTD_PEER is its command, called as
#   `$NCTD_PEER $NCTD_PEER_DIR/<instance>.vrp <time limit s> <seed>` (NCTD_PEER_DIR: the same
#   instances in the peer's format; default DIR, with .txt), printing one CSV line
#   instance,time_limit_s,seed,cost,routes,feasible,wall_s. Its cost must be in the file's
#   distance convention (docs/VRPTW.md says how PyVRP was built and run for this).
set -euo pipefail
nctd=$1 dir=$2 bks=$3 limits=$4 distances=${5:-dimacs} objective=${6:-distance}
methods=${NCTD_METHODS:-${NCTD_METHOD:-search}}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# bench/vrptw_gap.sh $nctd $dir $bks \"$limits\" $distances $objective (methods: $methods)"
if [[ " $methods " == *" peer "* ]]; then
  : "${NCTD_PEER:?method peer needs NCTD_PEER, the command of the peer solver}"
  echo "# peer: $NCTD_PEER, instances from ${NCTD_PEER_DIR:-$dir}"
fi
echo "# $(date -u +%FT%TZ) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "instance,customers,vehicles,time_limit_s,method,distance,vehicles_used,bks_vehicles,bks,gap_pct,feasible" | tee "$work/rows.csv"
for file in "$dir"/*.txt; do
  name=$(basename "$file" .txt)
  "$nctd" import --format solomon --distances "$distances" --objective "$objective" "$file" -o "$work/$name.json" 2>/dev/null
  best=$(awk -F, -v n="$name" '$2 == n {print $4}' "$bks")
  best_vehicles=$(awk -F, -v n="$name" '$2 == n {print $3}' "$bks")
  for t in $limits; do
    for m in $methods; do
      rm -f "$work/$name.plan.json"
      if [ "$m" = peer ]; then
        peer_file=${NCTD_PEER_DIR:+$NCTD_PEER_DIR/$name.vrp}
        line=$($NCTD_PEER "${peer_file:-$file}" "$t" 1 2>/dev/null | tail -1) || line=
        python3 - "$line" "$t" "$best" "$name" "$best_vehicles" "$work/$name.json" <<'PY'
import json, sys
line, t, best, name, bv, day = sys.argv[1:7]
day = json.load(open(day))
n, k = len(day["users"]), len(day["vehicles"])
f = line.split(",") if line else []
if len(f) < 6 or f[5] not in ("1", "true", "True"):
    print(f"{name},{n},{k},{t},peer,,,{bv},{best},,false", flush=True)
    sys.exit(0)
cost, routes = float(f[3]), int(f[4])
gap = f"{100 * (cost - float(best)) / float(best) + 0.0:.3f}".replace("-0.000", "0.000") if best else ""
print(f"{name},{n},{k},{t},peer,{cost:.4f},{routes},{bv},{best},{gap},true", flush=True)
PY
        continue
      fi
      # hgs+threads=2: --method hgs --threads 2
      IFS=+ read -r method extra <<< "$m"
      opts=()
      if [ -n "$extra" ]; then
        IFS=+ read -ra kvs <<< "$extra"
        for kv in "${kvs[@]}"; do opts+=("--${kv%%=*}" "${kv#*=}"); done
      fi
      "$nctd" solve "$work/$name.json" --method "$method" "${opts[@]}" --time-limit "$t" --seed 1 -q -o "$work/$name.plan.json" || true
      python3 - "$work/$name.json" "$work/$name.plan.json" "$t" "$best" "$name" "$m" "$best_vehicles" <<'PY'
import json, os, sys
day, plan_file, t, best, name, m, bv = sys.argv[1:8]
day = json.load(open(day))
if not os.path.exists(plan_file):
    print(f"{name},{len(day['users'])},{len(day['vehicles'])},{t},{m},,,{bv},{best},,false", flush=True)
    sys.exit(0)
plan = json.load(open(plan_file))
used = [r for r in plan["routes"] if r["users"]]
distance = sum(r["travel"] for r in used)
gap = f"{100 * (distance - float(best)) / float(best) + 0.0:.3f}".replace("-0.000", "0.000") if best else ""
print(f"{name},{len(day['users'])},{len(day['vehicles'])},{t},{m},{distance:.4f},{len(used)},{bv},{best},{gap},{str(plan['feasible']).lower()}", flush=True)
PY
    done
  done
done | tee -a "$work/rows.csv"
# Per method, limit and class (C1, C2, R1, R2, RC1, RC2): files, those with more vehicles than the
# best-known row (worse under vehicles-distance whatever the distance), fewer, the mean distance gap over the
# files with as many vehicles as the row (all files when the row gives none), files without a feasible plan.
python3 - "$work/rows.csv" <<'PY'
import csv, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    cls = re.match(r"(RC|R|C)(\d)", r["instance"].upper())
    cls = cls.group(1) + cls.group(2) if cls else "?"
    for key in ((r["method"], r["time_limit_s"], cls), (r["method"], r["time_limit_s"], "all")):
        groups.setdefault(key, []).append(r)
print("# summary: method,time_limit_s,class,files,more_vehicles,fewer_vehicles,same_vehicles,mean_gap_pct_same_vehicles,no_plan")
for (m, t, cls), rs in sorted(groups.items()):
    ok = [r for r in rs if r["feasible"] == "true" and r["gap_pct"] != ""]
    more = sum(1 for r in ok if r["bks_vehicles"] and int(r["vehicles_used"]) > int(r["bks_vehicles"]))
    fewer = sum(1 for r in ok if r["bks_vehicles"] and int(r["vehicles_used"]) < int(r["bks_vehicles"]))
    same = [r for r in ok if not r["bks_vehicles"] or int(r["vehicles_used"]) == int(r["bks_vehicles"])]
    mean = sum(float(r["gap_pct"]) for r in same) / len(same) if same else float("nan")
    print(f"# summary: {m},{t},{cls},{len(rs)},{more},{fewer},{len(same)},{mean:.3f},{len(rs) - len(ok)}")
PY
