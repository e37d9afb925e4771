#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (fuzz_instance: the day file reader up
# to a built Instance; fuzz_solution: the plan reader and the evaluator;
# fuzz_travel_table: the OSRM and CSV table readers) with clang (libFuzzer +
# ASan + UBSan) into build-fuzz/ and runs each for SECONDS (default 60) on the committed seed
# corpus. New inputs go to build-fuzz/corpus/<target>/, never into fuzz/corpus/;
# a finding (crash, sanitizer report, leak, timeout, out-of-memory, or an
# exception other than nctd::InputError) is saved to build-fuzz/findings/<target>/
# and makes the script fail. Each target's last lines (executions, cov:, ft:)
# are printed and the whole log is kept in build-fuzz/<target>.log.
#
#   fuzz/run.sh 300                      # five minutes per target
#   fuzz/run.sh 60 fuzz_solution         # one target
#   fuzz/run.sh 0 fuzz_instance CRASH    # re-run one saved input
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
targets=(fuzz_instance fuzz_solution fuzz_travel_table)
[ $# -ge 2 ] && targets=("$2")
build=build-fuzz

mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DNCTD_FUZZ=ON \
  -DNCTD_BUILD_TESTS=OFF -DNCTD_BUILD_BENCH=OFF > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target "${targets[@]}" -j"$(nproc)"

if [ $# -ge 3 ]; then  # reproduce: run the saved inputs once each
  exec "$build/fuzz/$2" "${@:3}"
fi

status=0
for target in "${targets[@]}"; do
  seeds="fuzz/corpus/${target#fuzz_}"
  work="$build/corpus/${target#fuzz_}"
  findings="$build/findings/${target#fuzz_}"
  mkdir -p "$work" "$findings"
  echo "== $target: ${seconds} s on $seeds"
  set +e
  "$build/fuzz/$target" "$work" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -dict=fuzz/json.dict -artifact_prefix="$findings/" -print_final_stats=1 > "$build/$target.log" 2>&1
  rc=$?
  set -e
  grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|stat::peak_rss_mb' "$build/$target.log" || true
  if [ $rc -ne 0 ]; then
    echo "$target: FINDING (exit $rc); saved in $findings/:"
    grep -E 'ERROR|SUMMARY|terminate|what\(\)' "$build/$target.log" | head -20 || true
    ls "$findings"
    status=1
  fi
done
exit $status
