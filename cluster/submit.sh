#!/usr/bin/env bash
# Run a `stow sweep` study on a Slurm cluster: submits cluster/sweep.sbatch as an array of N
# tasks (one shard each), then cluster/merge.sbatch to run after every task has succeeded,
# and prints both job ids. See docs/cluster.md.
set -euo pipefail

usage() {
    cat <<'EOF'
Usage: cluster/submit.sh [-n N] [-c CPUS] [-d DIR] [-o FILE] [-t TASKS] MODEL [stow sweep options...]

Splits the study `stow sweep MODEL [options...]` into N shards, runs them as the tasks of
one Slurm job array and merges them into one CSV file when all have succeeded.

  -n N      the number of shards, the array's tasks (default 8)
  -c CPUS   CPUs per task, `stow sweep --jobs` in each (default 1)
  -d DIR    the folder of the shard files shard-1.csv .. shard-N.csv and of the jobs'
            logs (default results)
  -o FILE   the merged CSV file (default DIR/sweep.csv)
  -t TASKS  submit only these tasks of the N (a --array list: 3, or 2,5, or 4-6), to rerun
            tasks that failed; the merge then joins them with the shards already in DIR
  -h        this help

The stow sweep options are the study's (--vary, --sample, --samples, --seed, --set,
--until, ...); --out, --shard and --jobs come from this script. The stow binary is $STOW,
or `stow` on PATH. Other sbatch settings come from Slurm's own variables:
SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, SBATCH_QOS, ...

Example:
  cluster/submit.sh -n 8 models/stowage_box.stow \
      --sample 'bag.ratio=normal(0.4, 0.04)' --samples 100000 --seed 7
EOF
}

here=$(cd "$(dirname "$0")" && pwd)
shards=8
cpus=1
dir=results
out=
tasks=
while getopts 'n:c:d:o:t:h' opt; do
    case $opt in
    n) shards=$OPTARG ;;
    c) cpus=$OPTARG ;;
    d) dir=$OPTARG ;;
    o) out=$OPTARG ;;
    t) tasks=$OPTARG ;;
    h) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))

die() { echo "submit.sh: $*" >&2; exit 2; }
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "-n must be a whole number ≥ 1, not \`$shards\`"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die "-c must be a whole number ≥ 1, not \`$cpus\`"
[[ -f $1 ]] || die "no scenario \`$1\`"
for arg in "${@:2}"; do
    case $arg in
    -o | --out | --out=* | --shard | --shard=* | --jobs | --jobs=*)
        die "\`$arg\`: --out, --shard and --jobs are set by this script (-d, -n, -c)" ;;
    esac
done
stow=$(command -v "${STOW:-stow}") || die "no stow binary \`${STOW:-stow}\` (set STOW=/path/to/stow)"
[[ $stow == /* ]] || stow=$PWD/$stow
out=${out:-$dir/sweep.csv}
array=${tasks:-1-$shards}

# The jobs run in this directory (sbatch's default), with this environment.
mkdir -p "$dir"
export STOW=$stow STOW_SHARDS=$shards STOW_RESULTS=$dir

sweep=$(sbatch --parsable --export=ALL --array="$array" --cpus-per-task="$cpus" \
    --output="$dir/slurm-%A_%a.out" "$here/sweep.sbatch" "$@")
sweep=${sweep%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$sweep" --kill-on-invalid-dep=yes \
    --output="$dir/slurm-%j.out" "$here/merge.sbatch" "$out")
merge=${merge%%;*}

echo "sweep job $sweep: tasks $array of $shards, shards $dir/shard-I.csv, logs $dir/slurm-${sweep}_I.out"
echo "merge job $merge: after job $sweep succeeds, writes $out, log $dir/slurm-$merge.out"
