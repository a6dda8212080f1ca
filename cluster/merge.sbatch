#!/usr/bin/env bash
# The job that joins the shards of cluster/sweep.sbatch into the file one unsharded
# `stow sweep` writes, once every task of the array has succeeded. cluster/submit.sh
# submits it; by hand (docs/cluster.md):
#
#   STOW_SHARDS=8 sbatch --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes \
#       --output='results/slurm-%j.out' cluster/merge.sbatch results/sweep.csv
#
# Argument: the merged CSV file (default: $STOW_RESULTS/sweep.csv).
#
# Environment (as for sweep.sbatch):
#   STOW          the stow binary (default: `stow` on PATH)
#   STOW_SHARDS   N, the number of shards (required)
#   STOW_RESULTS  the folder of the shard files (default: results)
#
# It names every shard file, shard-1.csv to shard-N.csv, rather than a glob: a missing file
# is then an error that names it, even the last shard's.
#SBATCH --job-name=stow-merge
set -euo pipefail

stow=${STOW:-stow}
results=${STOW_RESULTS:-results}
shards=${STOW_SHARDS:?merge.sbatch: set STOW_SHARDS=N, the number of shards of the study}
out=${1:-$results/sweep.csv}

files=()
for ((i = 1; i <= shards; i++)); do
    files+=("$results/shard-$i.csv")
done
mkdir -p "$(dirname "$out")"

cmd=("$stow" merge "${files[@]}" -o "$out")
echo "merging $shards shards on $(hostname -s): $(printf '%q ' "${cmd[@]}")"
exec "${cmd[@]}"
