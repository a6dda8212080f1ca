#!/usr/bin/env bash
# One task of a `stow sweep` split across a Slurm job array: task I of `--array=1-N` runs
# the study's variants I-1, I-1+N, I-1+2N, ... (`stow sweep --shard I/N`) and writes them to
# $STOW_RESULTS/shard-I.csv. cluster/submit.sh submits it; by hand (docs/cluster.md):
#
#   STOW_SHARDS=8 sbatch --array=1-8 --output='results/slurm-%A_%a.out' \
#       cluster/sweep.sbatch models/stowage_box.stow --sample 'bag.ratio=normal(0.4, 0.04)' --samples 100000 --seed 7
#
# Arguments: the scenario and the study's options exactly as `stow sweep` takes them
# (--vary, --sample, --samples, --seed, --set, --until, ...), but not --out, --shard or
# --jobs: this script adds those.
#
# Environment (sbatch passes the submitting shell's on to the job):
#   STOW          the stow binary (default: `stow` on PATH)
#   STOW_SHARDS   N, the number of shards (default: the array's task count; it must be set
#                 when only some tasks are submitted, as in `--array=3` to rerun task 3)
#   STOW_RESULTS  the folder of the shard files (default: results, under the job's working
#                 directory, which is where sbatch was run)
# Threads: `stow sweep --jobs` is the task's --cpus-per-task (1 without it).
#SBATCH --job-name=stow-sweep
set -euo pipefail

stow=${STOW:-stow}
results=${STOW_RESULTS:-results}

if [[ -z ${SLURM_ARRAY_TASK_ID:-} ]]; then
    echo "sweep.sbatch: not an array task: submit it with sbatch --array=1-N (or use cluster/submit.sh)" >&2
    exit 2
fi
task=$SLURM_ARRAY_TASK_ID
if [[ -n ${STOW_SHARDS:-} ]]; then
    shards=$STOW_SHARDS
elif [[ ${SLURM_ARRAY_TASK_COUNT:-} == "${SLURM_ARRAY_TASK_MAX:-}" && ${SLURM_ARRAY_TASK_MIN:-} == 1 ]]; then
    shards=$SLURM_ARRAY_TASK_COUNT
else
    echo "sweep.sbatch: the array is not 1-N (--array=${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}," \
        "${SLURM_ARRAY_TASK_COUNT:-?} tasks): set STOW_SHARDS=N, the number of shards of the study" >&2
    exit 2
fi
if [[ $# -lt 1 ]]; then
    echo "sweep.sbatch: no scenario: pass the scenario and the study's stow sweep options as arguments" >&2
    exit 2
fi

mkdir -p "$results"
out="$results/shard-$task.csv"
# A failed task leaves no shard file (stow writes the file whole or not at all), so the
# folder shows which tasks are done; an old file of this task would hide a failure.
rm -f "$out"

cmd=("$stow" sweep "$@" --shard "$task/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$out")
echo "task $task of $shards on $(hostname -s): $(printf '%q ' "${cmd[@]}")"
exec "${cmd[@]}"
