#!/usr/bin/env bash
# Installs every build, test and benchmark dependency from Debian 12's archive.
# Used by README's set-up command and by .ci/run, so both see the same machine.
# Usage: deploy/install-deps.sh [--with-slow] [--with-slurm]
set -euo pipefail
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libtbb-dev nlohmann-json3-dev libcpp-httplib-dev libsqlite3-dev
  libvalijson-dev libgtest-dev libgmock-dev libbenchmark-dev libboost-math-dev libboost-dev
  libspdlog-dev zlib1g-dev
  sqlite3 curl librsvg2-bin python3-vtk9
  libopenmpi-dev openmpi-bin
)
# --with-slow: also what the slow tests and the benchmarks use (headless Chromium for the
# job-page screenshot, wrk for the HTTP load test, Yade and LAMMPS with GNU time for
# bench/peers.sh, matplotlib for bench/speed_accuracy/plot.py). Not needed for the default suite.
# --with-slurm: a one-node Slurm cluster for the tests labelled `slurm` (they start munged,
# slurmctld and slurmd themselves, as root) and the Slurm executor. Without it they skip.
for arg in "$@"; do
  case "$arg" in
    --with-slow) packages+=(chromium wrk yade lammps time python3-matplotlib) ;;
    --with-slurm) packages+=(slurm-wlm munge) ;;
    *) echo "install-deps: unknown option $arg (allowed: --with-slow, --with-slurm)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"
