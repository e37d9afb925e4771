#!/usr/bin/env bash
# Installs every Debian package nctd needs to build and test. Idempotent: only
# missing packages are installed, and apt-get update runs only when needed.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  coinor-libcbc-dev       # MILP (COIN-OR CBC)
  coinor-cbc              # the cbc program: tests of `nctd import-solution` solve an exported MPS with it
  libgeographiclib-dev    # Karney geodesics
  nlohmann-json3-dev libcli11-dev libfmt-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev  # fuzz/run.sh: libFuzzer (only recommended by clang, so named)
  clang-format            # scripts/check-format.sh (.clang-format)
  libtorch-dev            # the learned dispatcher (src/learn/torch/, LibTorch 1.13, CPU)
  libsqlite3-dev sqlite3  # experiment campaigns (src/experiment/store.h; sqlite3: scripts/slurm-selftest.sh)
  slurm-wlm munge         # cluster runs: scripts/slurm-experiment.sh, scripts/slurm-selftest.sh
  chromium                # the report page test (tests/apps/test_cli.cpp, Cli.TheReportPage...: headless)
  fonts-ipafont-gothic    # a Japanese font, so the printed report embeds one (Cli.TheReportPrints...); 12 MB, not
                          # fonts-noto-cjk's 91 MB: one gothic face is all a driver sheet needs (docs/DISPATCH.md)
  poppler-utils           # pdftotext, pdfinfo: that test reads each printed page; pdftoppm: scripts/report-figures.sh
  libcpp-httplib-dev      # nctd serve (src/service/)
  zlib1g-dev              # the model files' CRC-32 (src/learn/torch/checkpoint.h)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
