#!/usr/bin/env bash
# Speed against accuracy on the seed's own figures: the runs. Each packing (seed) is a process of
# its own on one thread, at most JOBS at once, so that the wall time of a run is a one-thread
# time and the sweep can share a machine.
#   bench/speed_accuracy/accuracy_runs.sh RUNS_DIR
# - crack cube (Paper IV Table IV at p0 = 0): examples/crack_cube.json at each CUBE_D
#   (scene.particle_diameter_mm, default "0.15 0.12 0.1 0.09 0.08 0.07"), via
#   bench/calibration/crack_cube_runs.sh into RUNS_DIR/cube_d<D>/p0_0_s<seed>/, and at each
#   CUBE_DT entry D:DT_SAFETY (default dt 0.7 at 0.15 … 0.08 mm and 0.9 at 0.1 mm) into
#   RUNS_DIR/cube_d<D>_dt<DT>/p0_0_s<seed>/;
# - lab cylinder (Paper III Table 2 at 85 MPa, the calibrated trial s5f-85 of
#   docs/calibration.md): examples/cylinder_blast.json at each CYL_D (mm, default "4 3 2 1.5";
#   the second diameter 1.5 D as Paper III's 2/3 mm) into RUNS_DIR/cyl_d<D>_s<seed>/, and at
#   each CYL_DT entry D:DT_SAFETY (default "3:0.7 3:0.9 2:0.7 2:0.9") into
#   RUNS_DIR/cyl_d<D>_dt<DT>_s<seed>/.
# The defaults are the runs of docs/speed.md, "Speed against accuracy": about 3100 CPU s.
# Environment: SEEDS ("1 2 3 4 5"), FIRST (cylinder runs D:SEED started before everything else,
# default "1.5:1": the most expensive one early), JOBS (2), NICE (19), BRISANCE (default
# build/engine/brisance; copy it aside so that a rebuild cannot change it mid-sweep). The load
# average at the start and end of each run goes to <run>.load, its CPU time (user and system
# seconds, all processes of the run) to <run>.cpu. A run whose folder holds a
# result is skipped, so the script can be re-run, and a run in progress is claimed
# (<run>.claim), so that a second invocation on the same RUNS_DIR shares the list instead of
# repeating it; accuracy_collect.py turns the folders into the CSVs.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$(dirname "$here")")
[[ $# -eq 1 && $1 != -h && $1 != --help ]] || { sed -n 2,24p "$0" | sed 's/^# \{0,1\}//'; exit 2; }
runs=$1
CUBE_D=${CUBE_D-"0.15 0.12 0.1 0.09 0.08 0.07"}
CUBE_DT=${CUBE_DT-"0.15:0.7 0.12:0.7 0.1:0.7 0.09:0.7 0.08:0.7 0.1:0.9"}
CYL_D=${CYL_D-"4 3 2 1.5"}
CYL_DT=${CYL_DT-"3:0.7 3:0.9 2:0.7 2:0.9"}
SEEDS=${SEEDS:-"1 2 3 4 5"}
FIRST=${FIRST-"1.5:1"}
export BRISANCE=${BRISANCE:-$root/build/engine/brisance} NICE=${NICE:-19} runs root here
[[ -x $BRISANCE ]] || { echo "needs $BRISANCE (set BRISANCE)" >&2; exit 2; }
mkdir -p "$runs"

# One line per run: "cube|cyl D SEED DT_SAFETY" (DT_SAFETY "-": the job's default).
items() {
  local f d s dt
  for f in $FIRST; do echo "cyl ${f%%:*} ${f##*:} -"; done
  for d in $CUBE_D; do for s in $SEEDS; do echo "cube $d $s -"; done; done
  for f in $CUBE_DT; do for s in $SEEDS; do echo "cube ${f%%:*} $s ${f##*:}"; done; done
  for d in $CYL_D; do for s in $SEEDS; do
    [[ " $FIRST " == *" $d:$s "* ]] || echo "cyl $d $s -"
  done; done
  for f in $CYL_DT; do for s in $SEEDS; do echo "cyl ${f%%:*} $s ${f##*:}"; done; done
}

echo "uptime before: $(uptime)" >&2
items | xargs -P "${JOBS:-2}" -L 1 bash -c '
  kind=$0 d=$1 seed=$2 dt=${3:--}
  TIMEFORMAT="%3U %3S"
  if [[ $kind == cube ]]; then
    dir=$runs/cube_d$d dts=
    if [[ $dt != - ]]; then dir=$runs/cube_d${d}_dt$dt dts=$dt; fi
    out=$dir/p0_0_s$seed
    mkdir -p "$dir"
    [[ -s $out/result.json ]] && exit 0
    mkdir "$out.claim" 2>/dev/null || exit 0
    { time D_MM=$d DT_SAFETY=$dts P0S=0 SEEDS=$seed JOBS=1 THREADS=1 \
      "$root/bench/calibration/crack_cube_runs.sh" "$dir" 2>/dev/null; } 2> "$out.cpu"
    uptime >> "$out.load"
    rmdir "$out.claim"
    exit 0
  fi
  tag=cyl_d${d}_s$seed sets=()
  if [[ $dt != - ]]; then tag=cyl_d${d}_dt${dt}_s$seed sets=(--set run.dt_safety=$dt); fi
  out=$runs/$tag
  [[ -s $out/result.json ]] && exit 0
  mkdir "$out.claim" 2>/dev/null || exit 0
  d2=$(awk "BEGIN { print 1.5 * $d }")
  uptime > "$out.load"
  # trial s5f-85 (bench/calibration/trials.csv) at diameter d
  { time OMP_WAIT_POLICY=passive nice -n "$NICE" "$BRISANCE" run \
    "$root/examples/cylinder_blast.json" --out "$out" --threads 1 --no-snapshots --quiet \
    --set seed="$seed" --set scene.particle_diameter_mm="$d" \
    --set scene.particle_diameter_2_mm="$d2" --set load.P_peak_MPa=85 \
    --set load.post_fraction=0.0025 --set scene.length_mm=140 --set run.t_end_us=200 \
    --set material.bending_factor=0.2 "${sets[@]}" > "$out.stdout" 2> "$out.stderr"; } \
    2> "$out.cpu" || echo "$tag: exit $? (see $out.stderr)" >&2
  uptime >> "$out.load"
  rmdir "$out.claim"'
echo "uptime after: $(uptime)" >&2
