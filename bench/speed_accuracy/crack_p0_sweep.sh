#!/usr/bin/env bash
# Paper IV Table IV on the crack cube: the fines exponent for each confinement p0, each row the
# summed FSD of REPLICAS packings (seeds 1..REPLICAS), through the CLI.
#   bench/speed_accuracy/crack_p0_sweep.sh [BUILD_DIR]      (default: build)
# Settings (environment): P0S (default "-0.2 -0.1 -0.05 0 0.05 0.15"), REPLICAS (5),
# SIZE_MM (3, Paper IV's small cube), D_MM (0.1), T_END_US (10), DT_SAFETY (0.5), THREADS (2),
# BRISANCE (the CLI, default BUILD_DIR/engine/brisance), OUT (the CSV, default
# crack_p0_sweep.csv here), APPEND=1 to add rows to an existing CSV. A p0 whose run fails
# (e.g. the energy-balance guard) is reported on stderr and left out of the CSV. Paper IV's full sweep (3 mm, 0.1 mm, 5 packings) is 30 runs
# of ~30k particles; see /work/notes/crack.md or the README for the measured cost.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
cli=${BRISANCE:-$build/engine/brisance}
[[ -x $cli ]] || { echo "needs $cli: cmake --build $build --target brisance (or set BRISANCE)" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
P0S=${P0S:-"-0.2 -0.1 -0.05 0 0.05 0.15"}
REPLICAS=${REPLICAS:-5}
SIZE_MM=${SIZE_MM:-3}
D_MM=${D_MM:-0.1}
T_END_US=${T_END_US:-10}
DT_SAFETY=${DT_SAFETY:-0.5}
THREADS=${THREADS:-2}
OUT=${OUT:-$here/crack_p0_sweep.csv}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "uptime before: $(uptime)" >&2
[[ ${APPEND:-0} == 1 && -s $OUT ]] ||
  echo "p0,replicas,particles,wall_s,alpha,alpha_err,s_f,s_f_err,fine_slope,fine_slope_err,largest_mass_fraction" >"$OUT"
for p0 in $P0S; do
  "$cli" run "$root/examples/crack_cube.json" --out "$work/p0_$p0" --threads "$THREADS" \
    --set "load.p0=$p0" --set "replicas=$REPLICAS" --set "scene.size_mm=$SIZE_MM" \
    --set "scene.particle_diameter_mm=$D_MM" --set "run.t_end_us=$T_END_US" \
    --set "run.dt_safety=$DT_SAFETY" --set "name=crack_p0_$p0" >"$work/p0_$p0.log" 2>&1 ||
    { echo "p0=$p0 failed:" >&2; tail -5 "$work/p0_$p0.log" >&2; continue; }
  /usr/bin/python3 "$here/crack_result_row.py" "$work/p0_$p0/result.json" "p0=$p0" replicas \
    particles wall_s alpha alpha_err s_f s_f_err fine_slope fine_slope_err \
    largest_mass_fraction | tee -a "$OUT"
done
echo "uptime after: $(uptime)" >&2
