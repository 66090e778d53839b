#!/bin/bash
# deploy/slurm/sweep.sbatch — one shard of a sweep per array task. Task K of an array of N
# runs `steerlab sweep SPEC --shard K/N` and writes OUTDIR/shard-K.json; deploy/slurm/merge.sbatch
# joins the N shards into the unsharded result. Submit both with deploy/slurm/submit.sh.
#
#   sbatch --array=1-N deploy/slurm/sweep.sbatch SPEC.json OUTDIR
#
# The array must count from 1 (--array=1-N): the task id is the shard number. Env: STEERLAB
# (the CLI, default `steerlab` on PATH). Each task runs its shard on the CPUs Slurm gave it.
#SBATCH --job-name=steerlab-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
spec=${1:?usage: sweep.sbatch SPEC.json OUTDIR}
out=${2:?usage: sweep.sbatch SPEC.json OUTDIR}
k=${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run as an array job: sbatch --array=1-N}
[ "${SLURM_ARRAY_TASK_MIN:-1}" = 1 ] && [ "${SLURM_ARRAY_TASK_MAX:-$n}" = "$n" ] ||
  { echo "sweep.sbatch: the array must be 1-$n (got $SLURM_ARRAY_TASK_MIN-$SLURM_ARRAY_TASK_MAX)" >&2; exit 2; }
# Written under a temporary name and renamed, so the merge never reads half a shard.
"${STEERLAB:-steerlab}" sweep "$spec" --shard "$k/$n" --workers "${SLURM_CPUS_PER_TASK:-1}" --json \
  >"$out/shard-$k.json.part"
mv "$out/shard-$k.json.part" "$out/shard-$k.json"
