#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (fuzz_instance: the day file reader up
# to a built Instance; fuzz_solution: the plan reader and the evaluator;
# fuzz_travel_table: the OSRM and CSV table readers; fuzz_request: the bytes of
# an HTTP connection to `nctd serve` through the request parser, the server's
# hooks and limits and the endpoints, without a socket) with clang (libFuzzer +
# ASan + UBSan) into build-fuzz/ and runs each for SECONDS (default 60) on the committed seed
# corpus fuzz/corpus/<name>/ with the dictionary fuzz/json.dict (fuzz_request:
# json.dict and http.dict). New inputs go to build-fuzz/corpus/<name>/, never into fuzz/corpus/;
# a finding (crash, sanitizer report, leak, timeout, out-of-memory, an
# exception other than nctd::InputError, or for fuzz_request a 500 reply or a
# reply or log line that is not JSON) is saved to build-fuzz/findings/<name>/
# and makes the script fail. Each target's last lines (executions, cov:, ft:)
# are printed and the whole log is kept in build-fuzz/<target>.log.
#
#   fuzz/run.sh 300                      # five minutes per target
#   fuzz/run.sh 60 fuzz_solution         # one target
#   fuzz/run.sh 0 fuzz_instance CRASH    # re-run one saved input
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
targets=(fuzz_instance fuzz_solution fuzz_travel_table fuzz_request)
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
  dict=fuzz/json.dict
  if [ "$target" = fuzz_request ]; then  # HTTP's words besides JSON's
    dict="$build/request.dict"
    cat fuzz/json.dict fuzz/http.dict > "$dict"
  fi
  echo "== $target: ${seconds} s on $seeds"
  set +e
  "$build/fuzz/$target" "$work" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -dict="$dict" -artifact_prefix="$findings/" -print_final_stats=1 > "$build/$target.log" 2>&1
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
