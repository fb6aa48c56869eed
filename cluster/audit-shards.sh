#!/bin/bash
#SBATCH --job-name=isojam-audit-shard
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=isojam-shard-%A_%a.out
# `isojam audit` in N shards, then their merge (docs/cluster.md, "An audit in shards"):
#   bash cluster/audit-shards.sh N ROOT [audit flags]          submits a Slurm job array of the N
#                                                              shards and the merge after them
#   LOCAL=1 bash cluster/audit-shards.sh N ROOT [audit flags]  runs the N shards here side by
#                                                              side, then the merge
# Shard K writes ROOT/shard-K (`isojam audit --shard K/N`); the merge (`isojam report --from
# ROOT/shard-1 … --out ROOT/merged`) writes the report and claims.csv of the whole audit.
# ISOJAM names the isojam executable (default: isojam on the PATH).
set -euo pipefail
ISOJAM=${ISOJAM:-isojam}
if [ $# -lt 2 ]; then
  echo "usage: [LOCAL=1] bash $0 N ROOT [audit flags, e.g. --quick]" >&2
  exit 2
fi
N=$1
ROOT=$2
shift 2
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # one shard, as a task of the array
  exec "$ISOJAM" audit "$@" --shard "$SLURM_ARRAY_TASK_ID/$N" --out "$ROOT/shard-$SLURM_ARRAY_TASK_ID"
fi
shards=()
for k in $(seq 1 "$N"); do
  shards+=("$ROOT/shard-$k")
done
if [ -n "${LOCAL:-}" ]; then
  pids=()
  for k in $(seq 1 "$N"); do
    "$ISOJAM" audit "$@" --shard "$k/$N" --out "$ROOT/shard-$k" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do
    wait "$pid"
  done
  exec "$ISOJAM" report --from "${shards[@]}" --out "$ROOT/merged"
fi
job=$(sbatch --parsable --array="1-$N" "$0" "$N" "$ROOT" "$@")
merge=$(printf '%q ' "$ISOJAM" report --from "${shards[@]}" --out "$ROOT/merged")
sbatch --dependency="afterok:${job%%;*}" --job-name=isojam-audit-merge \
  --output=isojam-merge-%j.out --wrap "$merge"
echo "submitted the $N shards (job $job) and their merge -> $ROOT/merged"
