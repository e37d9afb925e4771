#!/usr/bin/env bash
# Installs dependencies, configures and builds nctd into build/ (binary: build/nctd).
# Extra arguments go to CMake, e.g. scripts/build.sh -DNCTD_SANITIZE=ON.
# NCTD_BUILD_DIR overrides the build directory; NCTD_WERROR=ON adds -DNCTD_WERROR=ON (warnings as errors: CI).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir="${NCTD_BUILD_DIR:-build}"
mkdir -p "$build_dir"
werror=()
[ "${NCTD_WERROR:-OFF}" = ON ] && werror=(-DNCTD_WERROR=ON)
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${werror[@]}" "$@" > "$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" -j"$(nproc)"
