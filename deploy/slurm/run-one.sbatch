#!/bin/bash
# One `brisance run` as a Slurm batch job, all threads of one node's share:
#
#   sbatch deploy/slurm/run-one.sbatch examples/cylinder_blast.json            # → runs/<jobid>/
#   sbatch --cpus-per-task=32 --time=12:00:00 deploy/slurm/run-one.sbatch JOB.json OUT_DIR
#
# Command-line options of sbatch override the #SBATCH lines below.
#SBATCH --job-name=brisance
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.out
# Two minutes before the time limit Slurm sends SIGTERM to brisance (B: the batch step, which
# `exec` below makes brisance itself): the run stops cleanly with its partial result.
#SBATCH --signal=B:TERM@120
set -euo pipefail
job=${1:?usage: sbatch run-one.sbatch JOB.json [OUT_DIR]}
out=${2:-runs/${SLURM_JOB_ID}}
threads=${SLURM_CPUS_PER_TASK:-1}
# One OpenMP thread per allocated core, kept on its core; the result does not depend on the count.
export OMP_NUM_THREADS=$threads OMP_PLACES=cores OMP_PROC_BIND=close
exec brisance run "$job" --out "$out" --threads "$threads"
