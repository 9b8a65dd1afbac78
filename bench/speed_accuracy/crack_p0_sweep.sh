#!/usr/bin/env bash
# Paper IV Table IV on the crack cube: the fines exponent for each confinement p0, each row the
# summed FSD of REPLICAS packings (seeds 1..REPLICAS), through the CLI.
#   bench/speed_accuracy/crack_p0_sweep.sh [BUILD_DIR]      (default: build)
# Settings (environment): P0S (default "-0.2 -0.1 -0.05 0 0.05 0.15"), REPLICAS (5),
# SIZE_MM (3, Paper IV's small cube), D_MM (0.1), T_END_US (10), DT_SAFETY (0.5), THREADS (2),
# BRISANCE (the CLI, default BUILD_DIR/engine/brisance), OUT (the CSV, default
# crack_p0_sweep.csv here), APPEND=1 to add rows to an existing CSV. A p0 whose run fails
# (e.g. the energy-balance guard) is reported on stderr and left out of the CSV. Paper IV's full sweep (3 mm, 0.1 mm, 5 packings) is 30 runs
# of ~30k particles; bench/README.md gives the measured cost.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/sweep_common.sh"
sweep_setup "${1:-}"
P0S=${P0S:-"-0.2 -0.1 -0.05 0 0.05 0.15"}
REPLICAS=${REPLICAS:-5}
SIZE_MM=${SIZE_MM:-3}
D_MM=${D_MM:-0.1}
T_END_US=${T_END_US:-10}
DT_SAFETY=${DT_SAFETY:-0.5}
THREADS=${THREADS:-2}
OUT=${OUT:-$here/crack_p0_sweep.csv}
columns=(replicas particles wall_s alpha alpha_err s_f s_f_err fine_slope fine_slope_err
  largest_mass_fraction)
echo "uptime before: $(uptime)" >&2
[[ ${APPEND:-0} == 1 && -s $OUT ]] || crack_sweep_header p0
for p0 in $P0S; do
  crack_sweep_row "p0_$p0" "p0=$p0" "load.p0=$p0" "scene.particle_diameter_mm=$D_MM" \
    "run.dt_safety=$DT_SAFETY"
done
echo "uptime after: $(uptime)" >&2
