#!/usr/bin/env bash
# Paper IV Table IV on the shipped crack cube: one `brisance run examples/crack_cube.json` per
# confinement p0 and packing (seed), each packing a process of its own so that two can run at
# once on a shared machine (a job with "replicas": 5 runs seeds 1..5 one after another and gives
# the same fragments). crack_cube_table_iv.py then sums each level's five packings and fits them.
#   bench/calibration/crack_cube_runs.sh RUNS_DIR
# Environment: P0S (default "0 -0.2 0.15 0.05 -0.15 -0.1 -0.05 0.07 0.1": the most informative
# levels first), SEEDS ("1 2 3 4 5"), JOBS (2 processes at once), THREADS (1 each), BRISANCE
# (default build/engine/brisance), D_MM (scene.particle_diameter_mm; default the example's 0.1),
# DT_SAFETY (run.dt_safety; default the example's 0.5), NICE (niceness of each run, default
# 10). Each run goes to RUNS_DIR/p0_<p0>_s<seed>/ (result.json,
# fragments.csv; the load average at its start in p0_<p0>_s<seed>.load); a folder that
# already holds a result is skipped, so the script can be re-run.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$(dirname "$here")")
[[ $# -eq 1 && $1 != -h && $1 != --help ]] || { sed -n 2,13p "$0" | sed 's/^# \{0,1\}//'; exit 2; }
runs=$1
P0S=${P0S:-"0 -0.2 0.15 0.05 -0.15 -0.1 -0.05 0.07 0.1"}
SEEDS=${SEEDS:-"1 2 3 4 5"}
export BRISANCE=${BRISANCE:-$root/build/engine/brisance} THREADS=${THREADS:-1} runs root
export NICE=${NICE:-10} D_SET=${D_MM:+scene.particle_diameter_mm=$D_MM}
export DT_SET=${DT_SAFETY:+run.dt_safety=$DT_SAFETY}
mkdir -p "$runs"
echo "uptime before: $(uptime)" >&2
for p0 in $P0S; do for s in $SEEDS; do echo "$p0 $s"; done; done |
  xargs -P "${JOBS:-2}" -L 1 bash -c '
    out="$runs/p0_$0_s$1"
    [[ -s $out/result.json ]] && exit 0
    uptime > "$out.load"
    OMP_WAIT_POLICY=passive nice -n "$NICE" "$BRISANCE" run "$root/examples/crack_cube.json" \
      --out "$out" --threads "$THREADS" --no-snapshots --quiet \
      --set load.p0="$0" --set seed="$1" ${D_SET:+--set "$D_SET"} \
      ${DT_SET:+--set "$DT_SET"} > "$out.stdout" 2> "$out.stderr" ||
      echo "p0 = $0, seed $1: exit $? (see $out.stderr)" >&2'
echo "uptime after: $(uptime)" >&2
