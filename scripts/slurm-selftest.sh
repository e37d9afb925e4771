#!/usr/bin/env bash
# Makes the cluster mode real on one machine (issue 13): starts a private single-node Slurm (Debian
# slurm-wlm + munge; config, state and logs in a temporary directory, its own ports), submits a 3-task job
# array of scripts/slurm-experiment.sh on a tiny campaign, merges the shards and checks that the merged
# cells equal a single-machine run of the same campaign (iteration budgets: the results do not depend on the
# load); then the same for a label set (scripts/slurm-label.sh, nctd label --merge: byte for byte one run's
# file, runtime_ms aside). Stops its daemons on exit. Needs root (munged and slurmd run as root here).
# Usage: scripts/slurm-selftest.sh [NCTD=build/nctd]     Exit 0 pass, 1 mismatch, 77 Slurm not available.
set -euo pipefail
nctd=$(readlink -f "${1:-build/nctd}")
root=$(cd "$(dirname "$0")/.." && pwd)
for tool in slurmctld slurmd munged sbatch sqlite3; do
  command -v "$tool" > /dev/null || { echo "slurm-selftest: $tool missing (scripts/install-deps.sh)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "slurm-selftest: needs root to start munged and slurmd"; exit 77; }
tmp=$(mktemp -d /tmp/nctd-slurm.XXXXXX)
host=$(hostname -s)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp"/{state,spool,munge,log,out}
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" --pid-file="$tmp/munge/pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed"
pids+=("$(cat "$tmp/munge/pid")")
cpus=$(nproc)
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
cat > "$tmp/slurm.conf" << CONF
ClusterName=nctd-selftest
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  [ -f "$tmp/slurmctld.pid" ] && [ -f "$tmp/slurmd.pid" ] && sinfo -h -o %T 2> /dev/null | grep -qE "idle|mix" && break
  sleep 1
done
pids+=("$(cat "$tmp/slurmctld.pid" 2> /dev/null || true)" "$(cat "$tmp/slurmd.pid" 2> /dev/null || true)")
if ! sinfo -h -o %T 2> /dev/null | grep -qE "idle|mix"; then
  echo "slurm-selftest: the node did not come up; logs:"
  tail -n 20 "$tmp/log/"*.log
  exit 77
fi
cat > "$tmp/campaign.json" << 'JSON'
{"format": "nctd-experiment/1", "name": "slurm-selftest",
 "methods": [{"label": "search-80", "method": "search", "options": {"max-iterations": 80}, "runs": 2},
             {"label": "insertion", "method": "insertion"}],
 "sets": [{"family": "maebashi-sim", "users": 10, "count": 4, "first_seed": 1, "vehicles": 3}]}
JSON
cd "$root"
sbatch --wait --array=1-3 --output="$tmp/out/task-%a.out" scripts/slurm-experiment.sh "$tmp/campaign.json" \
  "$tmp/out" "$nctd" > /dev/null
shards=$(ls "$tmp"/out/shard-*.db 2> /dev/null | wc -l)
[ "$shards" -eq 3 ] || { echo "slurm-selftest: FAIL: $shards shard databases, not 3"; cat "$tmp"/out/task-*.out; exit 1; }
for db in "$tmp"/out/shard-*.db; do
  [ "$(sqlite3 "$db" 'SELECT count(*) FROM cells')" -eq 4 ] || { echo "slurm-selftest: FAIL: $db has not 4 cells"; exit 1; }
done
"$nctd" experiment --merge "$tmp/merged.db" "$tmp"/out/shard-*.db -q
"$nctd" experiment "$tmp/campaign.json" --db "$tmp/single.db" -q
query="SELECT method, instance, run, seed, feasible, printf('%.9f', objective), options FROM cells ORDER BY 1, 2, 3"
sqlite3 "$tmp/merged.db" "$query" > "$tmp/merged.txt"
sqlite3 "$tmp/single.db" "$query" > "$tmp/single.txt"
cells=$(wc -l < "$tmp/single.txt")
if ! diff "$tmp/merged.txt" "$tmp/single.txt" > /dev/null || [ "$cells" -ne 12 ]; then
  echo "slurm-selftest: FAIL: merged shards differ from a single run ($cells cells):"
  diff "$tmp/merged.txt" "$tmp/single.txt" || true
  exit 1
fi
label_args=(--family maebashi-sim -n 8 --vehicles 3 --count 6 --seed 1 --max-iterations 100)
sbatch --wait --array=1-3 --output="$tmp/out/label-%a.out" scripts/slurm-label.sh "$tmp/labels.jsonl" "$nctd" \
  "${label_args[@]}" > /dev/null
"$nctd" label --merge "$tmp"/labels.jsonl.shard-*.jsonl -o "$tmp/labels.jsonl" -q
"$nctd" label "${label_args[@]}" -o "$tmp/labels-single.jsonl" -q
strip() { sed -E 's/"runtime_ms":[0-9.e+-]+/"runtime_ms":0/g' "$1"; }
if ! diff <(strip "$tmp/labels.jsonl") <(strip "$tmp/labels-single.jsonl") > /dev/null; then
  echo "slurm-selftest: FAIL: the merged label shards differ from a single run"
  exit 1
fi
echo "slurm-selftest: pass: 3 array tasks, $cells cells merged equal a single-machine run; 3 label shards merged" \
  "equal one run's label set ($(($(wc -l < "$tmp/labels.jsonl") - 1)) records)"
exit 0
