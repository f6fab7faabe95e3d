#!/usr/bin/env bash
# submit.sh MANIFEST OUT TASKS [CPUS_PER_TASK] [extra sbatch options...]
# Submits a job array of TASKS shards and a dependent verify/merge job; prints both job ids.
set -euo pipefail
manifest=$(realpath "$1"); out=$(realpath -m "$2"); tasks=$3; cpus=${4:-1}; shift $(( $# >= 4 ? 4 : 3 ))
here=$(dirname "$(realpath "$0")")
export MANIFEST=$manifest OUT=$out TESSERA=${TESSERA:-$(command -v tessera || echo tessera)}
mkdir -p "$out"
array=$(sbatch --parsable --array=0-$((tasks - 1)) --cpus-per-task="$cpus" --chdir="$out" --export=ALL "$@" \
  "$here/tessera-array.sbatch")
verify=$(sbatch --parsable --dependency=afterany:"$array" --chdir="$out" --export=ALL "$@" "$here/verify-merge.sbatch")
echo "array=$array verify=$verify"
