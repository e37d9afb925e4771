#!/usr/bin/env bash
# Installs dependencies, configures and builds nctd into build/ (binary: build/nctd).
# Extra arguments go to CMake, e.g. scripts/build.sh -DNCTD_SANITIZE=ON.
# NCTD_BUILD_DIR overrides the build directory.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir="${NCTD_BUILD_DIR:-build}"
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" > "$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" -j"$(nproc)"
