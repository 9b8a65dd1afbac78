#!/usr/bin/env bash
# Regenerates (b) the time-step sweep and (c) the thread scaling, then draws them and the
# resolution charts of the seed's figures (accuracy_runs.sh's CSVs, when present).
#   bench/speed_accuracy/run_all.sh [BUILD_DIR]      (default: build)
# Takes ~3–5 min on the idle 2-core machine (most of it the 1e6-particle thread scaling).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
driver=$build/bench/sa_driver
[[ -x $driver ]] || { echo "needs $driver: cmake --build $build --target sa_driver" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
echo "uptime before: $(uptime)"
"$driver" dt_sweep "$here/dt_sweep.csv"
"$driver" threads "$here/threads.csv" ${CELLS:-29 63}
echo "uptime after: $(uptime)"
/usr/bin/python3 "$here/plot.py" "$here"
/usr/bin/python3 "$here/accuracy_plot.py" "$here"
