#!/bin/bash
# deploy/slurm/merge.sbatch — join the N shards of deploy/slurm/sweep.sbatch into the whole
# sweep: OUTDIR/sweep.json (cases and analyses equal to the unsharded run), and the same as
# CSV (sweep.csv: cases, analyses.csv: the analyses). Submitted by deploy/slurm/submit.sh
# with --dependency=afterok on the array, so it runs only when every shard succeeded.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID deploy/slurm/merge.sbatch OUTDIR N
#SBATCH --job-name=steerlab-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
out=${1:?usage: merge.sbatch OUTDIR N}
n=${2:?usage: merge.sbatch OUTDIR N}
shards=()
for k in $(seq 1 "$n"); do shards+=("$out/shard-$k.json"); done
cli=${STEERLAB:-steerlab}
"$cli" merge "${shards[@]}" --json >"$out/sweep.json.part"
"$cli" merge "${shards[@]}" --csv >"$out/sweep.csv"
"$cli" merge "${shards[@]}" --analyses-csv >"$out/analyses.csv"
mv "$out/sweep.json.part" "$out/sweep.json"
