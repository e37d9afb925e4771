#!/usr/bin/env bash
# Regenerates the report's figures (docs/DISPATCH.md, "Figures") and the bundled example pages from a built
# nctd: the Japanese example day examples/roster-ja/ as a page (examples/roster-ja/report.html), a screenshot of
# it, its printed PDF and that PDF's first driver sheet as a PNG (docs/figures/report/), and the README's
# examples/roster/report.html. The solves stop after --max-iterations 2000 so that the plans repeat exactly.
#   bash scripts/report-figures.sh          (NCTD=path/to/nctd, NCTD_CHROMIUM=path/to/chromium to override)
# Needs chromium and poppler-utils (pdftoppm), which scripts/install-deps.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."
nctd=${NCTD:-build/nctd}
chromium=${NCTD_CHROMIUM:-/usr/bin/chromium}
for tool in "$nctd" "$chromium" pdftoppm; do
  command -v "$tool" > /dev/null || { echo "report-figures: $tool missing (build first; scripts/install-deps.sh)"; exit 1; }
done
out=docs/figures/report
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
browser=("$chromium" --headless --no-sandbox --disable-gpu --hide-scrollbars "--user-data-dir=$work/profile")

# One example's day, plan and page: DIR, then import's own options.
page() {
  local dir=$1
  shift
  "$nctd" import "$dir/roster.csv" --fleet "$dir/fleet.csv" --pairs "$dir/pairs.csv" --facility 36.3895,139.0634 \
    "$@" -q -o "$work/day.json"
  "$nctd" solve "$work/day.json" --max-iterations 2000 -q -o "$work/plan.json"
  "$nctd" report "$work/day.json" "$work/plan.json" -o "$dir/report.html"
}

page examples/roster
page examples/roster-ja --date 2026-12-24
html="file://$PWD/examples/roster-ja/report.html"
# The page on a laptop's screen: the KPIs, the map and the timeline's start.
"${browser[@]}" --window-size=1000,1400 --screenshot="$out/report-page.png" "$html" 2> /dev/null
"${browser[@]}" --no-pdf-header-footer --print-to-pdf="$out/report.pdf" "$html" 2> /dev/null
# Page 3 is the first vehicle's sheet (page 1 the KPIs, page 2 the map and the timeline).
pdftoppm -f 3 -l 3 -r 90 -png -singlefile "$out/report.pdf" "$out/driver-sheet"
ls -l "$out"
