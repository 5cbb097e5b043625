#!/bin/bash
# A hauv campaign as a Slurm job array: one shard per array task, merged afterwards.
#
#   sbatch --array=0-15 slurm/campaign.sbatch            # 16 shards of the built-in spec
#   sbatch --array=0-15 --export=ALL,RUNS=10000,SEED=3 slurm/campaign.sbatch
#   # when every task has finished:
#   hauv campaign merge campaign-shards/shard-* --out campaign
#
# Each task runs the runs i with i mod N = K (K = SLURM_ARRAY_TASK_ID, N =
# SLURM_ARRAY_TASK_COUNT; `hauv campaign` reads both), so the array must start at 0. A task that
# was preempted or failed is resubmitted with the same array index and continues where it
# stopped (--resume skips the runs already in its runs.jsonl). Results are identical to an
# unsharded campaign with the same seed, whatever the shard count or the cores per task.
# An array that is stepped (--array=0-15:2), 1-based (--array=1-16) or has failed tasks leaves
# runs no shard did: `merge` finds them (it checks that the shards are 0…N-1 of one N and that
# every run of the spec is there) and exits 2 naming them and the shards not given; finish the
# missing tasks (resubmit their indices) or pass --allow-incomplete to merge what exists.
#SBATCH --job-name=hauv-campaign
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=campaign-shards/slurm-%A_%a.out

set -euo pipefail
RUNS=${RUNS:-1000}
SEED=${SEED:-1}
HAUV=${HAUV:-hauv}
OUT="campaign-shards/shard-${SLURM_ARRAY_TASK_ID}"
mkdir -p campaign-shards
args=(campaign --runs "$RUNS" --seed "$SEED" --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT")
[ -n "${SPEC:-}" ] && args+=(--spec "$SPEC")
if [ -f "$OUT/spec.json" ]; then args+=(--resume); fi
exec "$HAUV" "${args[@]}"
