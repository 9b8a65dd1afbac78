#!/bin/bash
# A sweep or a set of replicas as a Slurm job array: one array task = one `brisance run`.
#
#   Replicas (seeds 1..10 of one job):
#     sbatch --array=0-9 deploy/slurm/sweep-array.sbatch JOB.json
#   A parameter sweep: one line of --set assignments per point, e.g. points.txt:
#       load.P_peak_MPa=35 material.strain_threshold=0.0004
#       load.P_peak_MPa=85 material.strain_threshold=0.0004
#     sbatch --array=0-1 deploy/slurm/sweep-array.sbatch JOB.json points.txt
#   Add %N to --array (e.g. --array=0-99%10) to run at most N tasks at once.
#
# Task i writes sweep/<array job id>/<i>/result.json; the line (or seed) it ran is in
# sweep/<array job id>/<i>/point.txt. Collect the fitted exponents afterwards with, e.g.,
#   for d in sweep/<id>/*/; do echo "$(cat $d/point.txt) $(jq .fit.alpha $d/result.json)"; done
#SBATCH --job-name=brisance-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
job=${1:?usage: sbatch --array=0-N sweep-array.sbatch JOB.json [POINTS.txt]}
points=${2:-}
i=${SLURM_ARRAY_TASK_ID:?submit with --array}
threads=${SLURM_CPUS_PER_TASK:-1}
out="sweep/${SLURM_ARRAY_JOB_ID}/${i}"
args=()
if [[ -n "$points" ]]; then
  line=$(sed -n "$((i + 1))p" "$points")
  [[ -n "$line" ]] || { echo "error: $points has no line $((i + 1)) for array task $i" >&2; exit 2; }
  read -r -a assignments <<< "$line"
  for a in "${assignments[@]}"; do args+=(--set "$a"); done
else
  line="seed=$((i + 1))"
  args=(--set "$line")
fi
mkdir -p "$out"
echo "$line" > "$out/point.txt"
export OMP_NUM_THREADS=$threads OMP_PLACES=cores OMP_PROC_BIND=close
exec brisance run "$job" --out "$out" --threads "$threads" "${args[@]}"
