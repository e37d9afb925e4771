#!/usr/bin/env python3
"""Replan churn study (issue 34): on generated days, a replan at --now with one cancellation and one addition.

For each day: the plan is --method's (default hgs, as nctd replan's; a fixed iteration budget, deterministic); the cancelled user is the one with
the latest pickup; the added user lives at the home of the first user of another day of the family (seed + 1000) whose
pickup is at least 40 minutes after --now, with that home's times. Each binary given with --binary LABEL=PATH replans the same day with the same method; the study
counts the users to call (vehicle changed, or pickup moved by --call-minutes or more; the cancelled and the added
users aside) from each plan's `changes`, and its objective (OT, the paper's mean + max) from the written plan.
Prints a Markdown table per binary and the totals, and how it was run.
Usage: bench/replan_churn.py --binary before=/tmp/old/nctd --binary after=build/nctd [--days 20] [--family F]
       [--users 20] [--now 08:10] [--iterations 5000] [--extra "--change-cost 0"]"""
import argparse, json, os, subprocess, sys, tempfile, platform, datetime

ap = argparse.ArgumentParser()
ap.add_argument("--binary", action="append", required=True, help="LABEL=PATH of an nctd binary (repeat)")
ap.add_argument("--days", type=int, default=20)
ap.add_argument("--first-seed", type=int, default=1)
ap.add_argument("--family", default="maebashi-sim")
ap.add_argument("--users", type=int, default=20)
ap.add_argument("--now", default="08:10")
ap.add_argument("--iterations", type=int, default=5000)
ap.add_argument("--method", default="hgs")
ap.add_argument("--call-minutes", type=float, default=5)
ap.add_argument("--extra", action="append", default=[], help="LABEL=flags added to that binary's replan")
a = ap.parse_args()
binaries = [b.split("=", 1) for b in a.binary]
extra = dict(e.split("=", 1) for e in a.extra)
gen = binaries[-1][1]

def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0,):
        raise RuntimeError(" ".join(cmd) + "\n" + r.stderr)
    return r

def minutes(t):
    if isinstance(t, (int, float)): return float(t)
    h, m = t.split(":")[:2]
    return int(h) * 60 + float(m)

print(f"# replan churn: {a.days} {a.family} days of N = {a.users} (seeds {a.first_seed}..{a.first_seed + a.days - 1}), "
      f"replan at {a.now}, one cancellation (the latest pickup) and one addition, {a.method} with --max-iterations "
      f"{a.iterations} (deterministic); {platform.node()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}, "
      f"{datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC")
rows = {label: [] for label, _ in binaries}
with tempfile.TemporaryDirectory() as tmp:
    for i in range(a.days):
        seed = a.first_seed + i
        day, plan, other = (os.path.join(tmp, f) for f in (f"day{seed}.json", f"plan{seed}.json", f"o{seed}.json"))
        run([gen, "generate", "--family", a.family, "-n", str(a.users), "--seed", str(seed), "-o", day])
        run([gen, "generate", "--family", a.family, "-n", str(a.users), "--seed", str(seed + 1000), "-o", other])
        run([gen, "solve", day, "--method", a.method, "--max-iterations", str(a.iterations), "-o", plan, "-q"])
        d = json.load(open(day))
        latest = max(d["users"], key=lambda u: minutes(u["pickup"]))["id"]
        late = [u for u in json.load(open(other))["users"] if minutes(u["pickup"]) >= minutes(a.now) + 40]
        new = dict(late[0]); new["id"] = "added1"
        add = os.path.join(tmp, f"add{seed}.json"); json.dump(new, open(add, "w"))
        for label, binary in binaries:
            out, day2 = os.path.join(tmp, f"{label}-{seed}.json"), os.path.join(tmp, f"{label}-day{seed}.json")
            cmd = [binary, "replan", day, plan, "--now", a.now, "--cancel", latest, "--add", add, "--method", a.method,
                   "--max-iterations", str(a.iterations), "--day-out", day2, "-o", out, "-q"] + extra.get(label, "").split()
            try:
                run(cmd)
            except RuntimeError as e:
                rows[label].append((seed, None, None, None, str(e).splitlines()[-1])); continue
            j = json.load(open(out))
            calls = moved = 0
            for c in j["changes"]:
                if c["kind"] in ("cancelled", "added"): continue
                far = abs(minutes(c["to"]["time"]) - minutes(c["from"]["time"])) >= a.call_minutes
                moved += c["kind"] == "moved"
                calls += c["kind"] == "moved" or far
            rows[label].append((seed, calls, moved, j["objective"]["ot"], ""))
for label, r in rows.items():
    ok = [x for x in r if x[1] is not None]
    print(f"\n## {label} ({dict(binaries)[label]} {extra.get(label, '')})\n")
    print("| day | users to call | of them moved | OT |\n|---|---|---|---|")
    for seed, calls, moved, ot, err in r:
        print(f"| {seed} | {calls if calls is not None else 'refused'} | {moved if moved is not None else ''} | "
              f"{ot if ot is None else f'{ot:.3f}'} {err} |")
    if ok:
        print(f"\n{label}: {len(ok)} days; users to call: total {sum(x[1] for x in ok)}, mean {sum(x[1] for x in ok)/len(ok):.2f}, "
              f"max {max(x[1] for x in ok)}; moved: total {sum(x[2] for x in ok)}; mean OT {sum(x[3] for x in ok)/len(ok):.3f}")
