#!/usr/bin/env bash
# Time to solution of the shipped examples: wall time, simulated µs per wall second, the share
# of building the scene, and the fracturing run's step rate against the same scene left intact
# (the same job with unbreakable beams). One row per case and binary; with BASE set, the
# baseline binary runs each case right after the candidate (paired, same load).
#   bench/time_to_solution.sh [BUILD_DIR]           (default: build)
# Settings (environment): CASES (default "quickstart crack_cube cylinder_3mm cylinder_2mm"),
# THREADS (2), BRISANCE (the CLI), BASE (a second CLI to pair with), OUT (default
# bench/tts/time_to_solution.csv), INTACT=0 to skip the intact twins, WITH_PEERS=1 to run
# bench/peers.sh afterwards (its table also in bench/tts/peers.md) (per step and per simulated µs against LAMMPS and Yade, ~5 min;
# needs the peer_punch target and the peer scripts). Idle, 2 threads: ~5 min without the peers
# (the 2 mm cylinder, 590k particles, is most of it).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/speed_accuracy
source "$here/sweep_common.sh"
sweep_setup "${1:-}"
CASES=${CASES:-"quickstart crack_cube cylinder_3mm cylinder_2mm"}
OUT=${OUT:-$root/bench/tts/time_to_solution.csv}
mkdir -p "$(dirname "$OUT")"
columns=(status particles steps dt_ratio wall_s scene_build_s scene_share run_s
  simulated_us_per_s run_particle_steps_per_s fragments largest_mass_fraction balance_error)
sweep_header case binary variant
echo "uptime before: $(uptime)" >&2
candidate=$cli
for c in $CASES; do
  case $c in
    cylinder_3mm) example=cylinder_blast sets=() ;;
    cylinder_2mm) example=cylinder_blast sets=("scene.particle_diameter_mm=2") ;;
    *) example=$c sets=() ;;
  esac
  for variant in fracturing intact; do
    [[ $variant == fracturing || ${INTACT:-1} == 1 ]] || continue
    extra=()
    [[ $variant == fracturing ]] || extra=("material.strain_threshold=1")
    for bin in candidate base; do
      [[ $bin == candidate || -n ${BASE:-} ]] || continue
      cli=$candidate
      [[ $bin == candidate ]] || cli=$BASE
      sweep_row "$example" "${c}_${variant}_$bin" "$c,$bin,$variant" "${sets[@]}" "${extra[@]}"
    done
  done
done
cli=$candidate
echo "uptime after: $(uptime)" >&2
if [[ ${WITH_PEERS:-0} == 1 ]]; then
  BUILD=$(dirname "$(dirname "$candidate")") "$root/bench/peers.sh" 100000 200 "${THREADS:-2}" |
    tee "$(dirname "$OUT")/peers.md"
fi
