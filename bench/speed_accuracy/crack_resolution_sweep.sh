#!/usr/bin/env bash
# Chart (a) of issue 6: cost and accuracy of the crack cube against resolution at p0 = 0, the
# fines exponent alpha compared with 5/3, through the CLI.
#   bench/speed_accuracy/crack_resolution_sweep.sh [BUILD_DIR]      (default: build)
# Settings (environment): DIAMETERS_MM (default "0.2 0.15 0.1 0.08"; the last is ~60k particles
# in the 3 mm cube), REPLICAS (1), SIZE_MM (3), T_END_US (10), THREADS (2), BRISANCE (the CLI,
# default BUILD_DIR/engine/brisance), OUT (default crack_resolution.csv here). Rows are written
# in the order run; a failed run is reported on stderr and skipped. An FSD with too few sizes
# to fit (0.2 and 0.15 mm at 3 mm) leaves the alpha/s_f fields empty.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/sweep_common.sh"
sweep_setup "${1:-}"
DIAMETERS_MM=${DIAMETERS_MM:-"0.2 0.15 0.1 0.08"}
REPLICAS=${REPLICAS:-1}
SIZE_MM=${SIZE_MM:-3}
T_END_US=${T_END_US:-10}
THREADS=${THREADS:-2}
OUT=${OUT:-$here/crack_resolution.csv}
columns=(particles steps wall_s particle_steps_per_s alpha alpha_err alpha_error_vs_5_3 s_f s_f_err)
echo "uptime before: $(uptime)" >&2
crack_sweep_header particle_diameter_mm
for d in $DIAMETERS_MM; do
  crack_sweep_row "d_$d" "particle_diameter_mm=$d" "load.p0=0" "scene.particle_diameter_mm=$d"
done
echo "uptime after: $(uptime)" >&2
