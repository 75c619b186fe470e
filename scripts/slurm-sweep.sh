#!/usr/bin/env bash
# One sweep over a Slurm job array: array task K of N runs `mshgnn sweep --shard K/N`, so the N
# tasks share the sweep's points between them on a shared file system (every point's run folder is
# locked by the task training it; a re-submitted array skips the points already finished and
# resumes the ones a killed task left).
#
#   sbatch --array=1-8 scripts/slurm-sweep.sh configs/experiments/contact-mini_cheetah-k4.toml \
#       runs/sweep-contact-k4 --seeds 0,5,42,3407
#
# Everything after the experiment file and the sweep folder is passed to `mshgnn sweep`.
#SBATCH --job-name=mshgnn-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
set -euo pipefail
if [ $# -lt 2 ]; then
    echo "usage: sbatch --array=1-N $0 CONFIG OUT [mshgnn sweep flags...]" >&2
    exit 2
fi
config=$1
out=$2
shift 2
k=${SLURM_ARRAY_TASK_ID:?run under sbatch --array}
# Arrays starting at 1: task K of N; SLURM_ARRAY_TASK_COUNT is the array's size.
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}
bin=${MSHGNN:-mshgnn}
exec "$bin" sweep --config "$config" --out "$out" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-0}" "$@"
