#!/bin/bash
# deploy/slurm/submit.sh SPEC.json OUTDIR N [sbatch options...] — submit a sweep as an array
# of N shards (deploy/slurm/sweep.sbatch) and the merge that waits for all of them
# (deploy/slurm/merge.sbatch, --dependency=afterok). Prints "ARRAY_JOB_ID MERGE_JOB_ID".
# OUTDIR must be on a file system every node sees; the result is OUTDIR/sweep.json.
# Extra options go to both sbatch calls (e.g. --partition=cae --time=01:00:00).
set -euo pipefail
spec=${1:?usage: submit.sh SPEC.json OUTDIR N [sbatch options...]}
out=${2:?usage: submit.sh SPEC.json OUTDIR N [sbatch options...]}
n=${3:?usage: submit.sh SPEC.json OUTDIR N [sbatch options...]}
shift 3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
spec=$(realpath "$spec")
mkdir -p "$out"
out=$(realpath "$out")
array=$(sbatch --parsable --array="1-$n" --chdir="$out" "$@" "$here/sweep.sbatch" "$spec" "$out")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --chdir="$out" \
  "$@" "$here/merge.sbatch" "$out" "$n")
echo "${array} ${merge%%;*}"
