#!/usr/bin/env bash
# What the time step costs in accuracy on the seed's own scenes: each example run at each
# dt_safety, its energy balance and FSD estimators in one CSV row.
#   bench/speed_accuracy/dt_scenes_sweep.sh [BUILD_DIR]      (default: build)
# Settings (environment): DTS (default "0.5 0.6 0.7 0.8 0.9"), SCENES (default "quickstart
# crack_cube cylinder_blast"), CRACK_REPLICAS (5: the crack cube's packings, pooled into one
# FSD as in Paper IV), THREADS (2); a dt_safety above 1 runs as an "unsafe" job, BRISANCE (the CLI), OUT (default dt_scenes.csv here),
# APPEND=1 to add rows to an existing CSV. Idle, 2 threads: ~15 min for the default set (the
# 166k-particle cylinder is most of it).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/sweep_common.sh"
sweep_setup "${1:-}"
DTS=${DTS:-"0.5 0.6 0.7 0.8 0.9"}
SCENES=${SCENES:-"quickstart crack_cube cylinder_blast"}
CRACK_REPLICAS=${CRACK_REPLICAS:-5}
OUT=${OUT:-$here/dt_scenes.csv}
columns=(status replicas particles steps dt_s dt_crit_s dt_ratio wall_s scene_build_s run_s
  simulated_us_per_s balance_error max_balance_error fragments largest_mass_fraction
  single_mass_fraction s10_mass_fraction boulders crushing alpha alpha_err s_f s_f_err
  fine_slope fine_slope_err fines_alpha fines_alpha_err fines_alpha_weighted mpf_crushing
  mpf_branching_merging mpf_boulders broken_beams)
echo "uptime before: $(uptime)" >&2
[[ ${APPEND:-0} == 1 && -s $OUT ]] || sweep_header scene dt_safety
for scene in $SCENES; do
  extra=()
  [[ $scene != crack_cube ]] || extra=("replicas=$CRACK_REPLICAS")
  for dt in $DTS; do
    unsafe=false  # above 1 only as an explicitly unsafe run, to find where it fails
    awk "BEGIN { exit !($dt > 1) }" && unsafe=true
    sweep_row "$scene" "${scene}_dt_$dt" "$scene,$dt" "run.dt_safety=$dt" "unsafe=$unsafe" \
      "${extra[@]}"
  done
done
echo "uptime after: $(uptime)" >&2
