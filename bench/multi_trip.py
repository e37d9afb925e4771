#!/usr/bin/env python3
"""Second trips study (issue 34, docs/PROBLEM.md "Multi-trip"): generated days whose fleet is cut until one trip
per vehicle cannot serve everyone, planned again with params.max_trips 2.

For each day (`nctd generate --family F -n N --seed s`): the generated fleet (the paper's) is planned as it is
(one trip, the reference OT); then the fleet is cut to its first --keep share of vehicles (at least 1). With one
trip, `nctd solve --method search --allow-unassigned` gives the most users a one-trip plan serves; with
--max-trips trips and --turnaround minutes, `nctd solve --method search` plans the day again. Every run has the
same deterministic budget (--iterations of search). The study counts, on the days where one trip leaves users
out: how many users one trip serves, whether the trips serve all, how many users ride on a second (or later)
trip, and the OT against the full fleet's one-trip plan. Prints a Markdown table, the totals and how it was run.
Usage: bench/multi_trip.py [--nctd build/nctd] [--days 20] [--family maebashi-sim] [--users 20] [--keep 0.5 | --drop K]
       [--max-trips 2] [--turnaround 5] [--iterations 2000]"""
import argparse, datetime, json, math, os, platform, subprocess, sys, tempfile

ap = argparse.ArgumentParser()
ap.add_argument("--nctd", default="build/nctd")
ap.add_argument("--days", type=int, default=20)
ap.add_argument("--first-seed", type=int, default=1)
ap.add_argument("--family", default="maebashi-sim")
ap.add_argument("--users", type=int, default=20)
ap.add_argument("--keep", type=float, default=0.5)
ap.add_argument("--drop", type=int, default=0, help="cut this many vehicles instead of keeping a share")
ap.add_argument("--max-trips", type=int, default=2)
ap.add_argument("--turnaround", type=float, default=5)
ap.add_argument("--iterations", type=int, default=2000)
a = ap.parse_args()


def solve(day, out, *extra):
    r = subprocess.run([a.nctd, "solve", day, "--method", "search", "--max-iterations", str(a.iterations),
                        "--time-limit", "120", "-q", "-o", out, *extra], capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise RuntimeError(f"solve {day}: exit {r.returncode}\n{r.stderr}")
    if not os.path.exists(out):
        return None  # no plan (one trip, nothing servable: --allow-unassigned still writes the partial plan)
    return json.load(open(out))


def served(plan):
    return sum(len(r["users"]) for r in plan["routes"]) if plan else 0


cut_text = f"fleet cut by {a.drop} vehicles" if a.drop else f"fleet cut to {a.keep:.0%} of the generated one"
print(f"# second trips: {a.days} {a.family} days of N = {a.users} (seeds {a.first_seed}..{a.first_seed + a.days - 1}), "
      f"{cut_text}, max_trips {a.max_trips}, turnaround {a.turnaround:g} min; "
      f"search --max-iterations {a.iterations} (deterministic) for every run; {platform.node()}, {os.cpu_count()} "
      f"cores, load {os.getloadavg()[0]:.2f}, {datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC")
print()
print("| day | vehicles | one trip serves | trips serve | on trip 2+ | OT full fleet | OT with trips | ratio |")
print("|---|---|---|---|---|---|---|---|")
totals = dict(days=0, users=0, one=0, trips_all=0, later=0, ratio=[])
with tempfile.TemporaryDirectory() as tmp:
    for i in range(a.days):
        seed = a.first_seed + i
        path = os.path.join(tmp, f"day{seed}.json")
        subprocess.run([a.nctd, "generate", "--family", a.family, "-n", str(a.users), "--seed", str(seed), "-o", path],
                       check=True, capture_output=True)
        day = json.load(open(path))
        full = solve(path, os.path.join(tmp, f"full{seed}.json"))
        keep = max(1, len(day["vehicles"]) - a.drop if a.drop else math.floor(len(day["vehicles"]) * a.keep))
        day["vehicles"] = day["vehicles"][:keep]
        cut = os.path.join(tmp, f"cut{seed}.json")
        json.dump(day, open(cut, "w"))
        one = solve(cut, os.path.join(tmp, f"one{seed}.json"), "--allow-unassigned")
        if served(one) == a.users and one.get("feasible"):
            print(f"| {day['name']} | {keep} | all {a.users} (one trip is enough: not counted) | | | | | |")
            continue
        day["params"]["max_trips"] = a.max_trips
        day["params"]["turnaround"] = a.turnaround
        trips_day = os.path.join(tmp, f"trips{seed}.json")
        json.dump(day, open(trips_day, "w"))
        trips = solve(trips_day, os.path.join(tmp, f"trips{seed}.plan.json"), "--allow-unassigned")
        later = sum(len(r["users"]) for r in trips["routes"] if r.get("trip", 1) > 1) if trips else 0
        all_served = bool(trips) and trips.get("feasible") and served(trips) == a.users
        ratio = trips["objective"]["ot"] / full["objective"]["ot"] if all_served and full else None
        totals["days"] += 1
        totals["users"] += a.users
        totals["one"] += served(one)
        totals["trips_all"] += 1 if all_served else 0
        totals["later"] += later
        if ratio: totals["ratio"].append(ratio)
        print(f"| {day['name']} | {keep} of {len(json.load(open(path))['vehicles'])} | {served(one)} | "
              f"{served(trips) if trips else 0}{'' if all_served else ' (partial)'} | {later} | "
              f"{full['objective']['ot']:.3f} | {trips['objective']['ot'] if all_served else float('nan'):.3f} | "
              f"{ratio if ratio else float('nan'):.3f} |")
print()
d = totals["days"]
if d:
    mean_ratio = sum(totals["ratio"]) / len(totals["ratio"]) if totals["ratio"] else float("nan")
    print(f"On the {d} days where one trip per vehicle leaves users out: one trip serves {totals['one']} of "
          f"{totals['users']} users; with {a.max_trips} trips every user is served on {totals['trips_all']} days, "
          f"{totals['later']} users riding on a later trip; OT with trips / OT of the full fleet's one-trip plan: "
          f"mean {mean_ratio:.3f} over the days served in full.")
else:
    print("No day needed a second trip at this cut of the fleet.")
