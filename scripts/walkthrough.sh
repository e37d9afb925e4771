#!/usr/bin/env bash
# The dispatcher's walkthrough of issue 34, end to end, on the Japanese example roster (examples/roster-ja/: extra
# columns 住所, 電話, 緊急連絡先, はい/いいえ, a days column, drivers and plates): import -> check -> solve -> report
# -> export (CSV for Excel, GeoJSON) -> replan (one cancellation, one addition) -> an over-full day (three cars:
# the plan serving the most users, partial) -> the same day with second trips (--max-trips 2). Every command is
# printed before it runs, with its output; the files go to OUT (default a fresh temporary directory), and the
# screenshots of the second-trip day (its page, its printed PDF, a sheet of a second trip) to
# docs/figures/walkthrough/. The solves stop after --max-iterations so that the plans repeat exactly.
#   bash scripts/walkthrough.sh [OUT]      (NCTD=path/to/nctd, NCTD_CHROMIUM=path/to/chromium to override)
set -euo pipefail
cd "$(dirname "$0")/.."
nctd=${NCTD:-build/nctd}
chromium=${NCTD_CHROMIUM:-/usr/bin/chromium}
out=${1:-$(mktemp -d)}
mkdir -p "$out"
figures=docs/figures/walkthrough
mkdir -p "$figures"
ex=examples/roster-ja

step() {  # prints the command (paths relative to OUT as $OUT), runs it, and shows its exit status
  echo
  echo "\$ ${*//$out/\$OUT}"
  set +e
  "$@" 2>&1 | sed "s|$out|\$OUT|g"
  local rc=${PIPESTATUS[0]}
  set -e
  echo "(exit $rc)"
}

echo "# walkthrough: $(date -u '+%Y-%m-%d %H:%M') UTC, $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg), nctd $("$nctd" --version 2>/dev/null || echo '(no --version)')"
import=("$nctd" import "$ex/roster.csv" --fleet "$ex/fleet.csv" --pairs "$ex/pairs.csv" --facility 36.3895,139.0634
        --date 2026-12-24)
step "${import[@]}" -o "$out/day.json"
step "$nctd" check "$out/day.json"
step "$nctd" solve "$out/day.json" --max-iterations 2000 -o "$out/plan.json"
step "$nctd" report "$out/day.json" "$out/plan.json" -o "$out/report.html"
step "$nctd" export "$out/day.json" "$out/plan.json" --format csv --excel -o "$out/plan.csv"
step head -c 300 "$out/plan.csv"
echo
step "$nctd" export "$out/day.json" "$out/plan.json" --format geojson -o "$out/plan.geojson"

# 08:10: u12 (the last pickup) cancels; a new user, at u10's home with its times (08:55), asks to come.
python3 - "$out/day.json" "$out/new-user.json" << 'EOF'
import json, sys
day = json.load(open(sys.argv[1]))
u = dict(next(x for x in day["users"] if x["id"] == "u10"))
u.update(id="u21", name="新規 利用者", extra={"住所": "前橋市（仮）", "電話": "027-000-1021"})
json.dump(u, open(sys.argv[2], "w"), ensure_ascii=False)
EOF
step "$nctd" replan "$out/day.json" "$out/plan.json" --now 08:10 --cancel u12 --add "$out/new-user.json" \
  --max-iterations 2000 -o "$out/replan.json" --day-out "$out/day-replan.json"
step "$nctd" report "$out/day-replan.json" "$out/replan.json" -o "$out/report-replan.html"  # with the call list

# An over-full day: three of the five cars (one trip each cannot serve all twenty).
head -4 "$ex/fleet.csv" > "$out/fleet-3.csv"
three=("$nctd" import "$ex/roster.csv" --fleet "$out/fleet-3.csv" --pairs "$ex/pairs.csv" --facility 36.3895,139.0634
       --date 2026-12-24)
step "${three[@]}" -o "$out/day-3.json"
step "$nctd" check "$out/day-3.json"
step "$nctd" solve "$out/day-3.json" --allow-unassigned --max-iterations 2000 -o "$out/plan-3.json"
step "$nctd" report "$out/day-3.json" "$out/plan-3.json" -o "$out/report-3.html"

# The same three cars, each allowed a second trip after 5 minutes at the facility.
step "${three[@]}" --max-trips 2 --turnaround 5 -o "$out/day-3-trips.json"
step "$nctd" check "$out/day-3-trips.json"
step "$nctd" solve "$out/day-3-trips.json" --max-iterations 2000 -o "$out/plan-3-trips.json"
step "$nctd" report "$out/day-3-trips.json" "$out/plan-3-trips.json" -o "$out/report-3-trips.html"
step "$nctd" export "$out/day-3-trips.json" "$out/plan-3-trips.json" --format csv --excel -o "$out/plan-3-trips.csv"

# Screenshots of the second-trip day: the page, its PDF, and the first sheet of a second trip.
if command -v "$chromium" > /dev/null && command -v pdftoppm > /dev/null; then
  browser=("$chromium" --headless --no-sandbox --disable-gpu --hide-scrollbars "--user-data-dir=$out/profile")
  html="file://$out/report-3-trips.html"
  "${browser[@]}" --window-size=1000,1400 --screenshot="$figures/second-trips-page.png" "$html" 2> /dev/null
  "${browser[@]}" --no-pdf-header-footer --print-to-pdf="$figures/second-trips.pdf" "$html" 2> /dev/null
  page=$(pdftotext -layout "$figures/second-trips.pdf" - | awk -v RS='\f' '/Driver sheet: .* trip 2/ && !p {p = NR} END {print p}')
  [ -n "$page" ] && pdftoppm -f "$page" -l "$page" -r 90 -png -singlefile "$figures/second-trips.pdf" \
    "$figures/second-trip-sheet"
  echo
  echo "figures: $(ls "$figures" | tr '\n' ' ')(the sheet is page $page of the PDF)"
else
  echo "figures: skipped (no chromium or pdftoppm; scripts/install-deps.sh installs them)"
fi
