#!/bin/sh
# Calibration trials of the lab cylinder (examples/cylinder_blast.json) from Paper III's stated
# settings: random 2+3 mm packing, P_post = 0.0025 P_peak, VOD 7300 m/s, 20 mm stemming, quiet
# mantle. The choice between the trials is made on the 85 MPa rows only; 35 and 166 MPa rows are
# predictions of the same settings. Run on a 140 mm long cylinder (half the length: half the
# particles; the fractions are mass fractions, and Paper I found the fragmentation independent of
# H/D), to 200 µs (the thesis: 400 µs). Each trial appends one row to trials.csv (trial.py).
#   bench/calibration/screen.sh P_MPa TRIAL...     e.g. screen.sh 85 s1 s2
# THREADS (default 2) and KEEP_RESULTS (a folder for each result.json) pass to trial.py.
set -e
cd "$(dirname "$0")/../.."
T=bench/calibration/trial.py
CSV=bench/calibration/trials.csv
JOB=examples/cylinder_blast.json
P=$1
shift
BASE="--set scene.particle_diameter_mm=2 --set scene.particle_diameter_2_mm=3 --set load.P_peak_MPa=$P --set load.post_fraction=0.0025 --set scene.length_mm=140 --set run.t_end_us=200"
run() { id=$1-$P; what=$2; shift 2; $T $CSV "$id" "$what" $JOB $BASE "$@"; }
for arg in "$@"; do
  case $arg in
    s1) run s1 "Paper III settings (post_scope all_particles)" ;;
    s1f) run s1f "Paper III settings, run to the end" ;;
    s2) run s2 "post_scope crack_faces" --set load.post_scope=crack_faces ;;
    s3) run s3 "post_scope bonded_only" --set load.post_scope=bonded_only ;;
    s4) run s4 "bond damping 1/us" --set material.bond_damping_per_us=1 ;;
    s5) run s5 "bending weight 0.2 (4x)" --set material.bending_factor=0.2 ;;
    s5f) run s5f "bending weight 0.2 (4x), run to the end" --set material.bending_factor=0.2 ;;
    s7) run s7 "bending weight 0.2 and bond damping 0.1/us" --set material.bending_factor=0.2 \
          --set material.bond_damping_per_us=0.1 ;;
    s6) run s6 "cube mass rho d^3 (density x 6/pi, HiDEM's code)" \
          --set material.density_kg_m3=4583.662 ;;
    *) echo "unknown trial $arg" >&2; exit 2 ;;
  esac
done
