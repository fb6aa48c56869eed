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
# With --decide among the flags, ROOT is a folder that already holds the pilot (an audit, or a
# merge such as ROOT/merged above): shard K runs the K-th slice of the second stage into
# ROOT/decide/shard-K-of-N (`isojam audit --decide --shard K/N --out ROOT`) and the merge writes
# ROOT/decide.
# The audit flags go to every shard as given: `--engine lammps [--ranks R] [--scenes LIST]`
# relaxes the scenes through LAMMPS in every shard (ISOJAM_LMP and ISOJAM_MPIRUN as exported
# to the jobs; with --ranks R, give each task R CPUs: sbatch --cpus-per-task), and the merge
# reads the engine back from the shards' records (shards of different engines do not merge).
# ISOJAM names the isojam executable (default: isojam on the PATH).
set -euo pipefail
ISOJAM=${ISOJAM:-isojam}
if [ $# -lt 2 ]; then
  echo "usage: [LOCAL=1] bash $0 N ROOT [audit flags, e.g. --quick, --engine lammps --scenes fig3b, or --decide --budget 20m]" >&2
  exit 2
fi
N=$1
ROOT=$2
shift 2
decide=
for flag in "$@"; do
  if [ "$flag" = --decide ]; then
    decide=1
  fi
done
# where shard K writes (its --out, and the folder the merge reads), and the merged folder
shard_out() { if [ -n "$decide" ]; then echo "$ROOT"; else echo "$ROOT/shard-$1"; fi; }
shard_dir() { if [ -n "$decide" ]; then echo "$ROOT/decide/shard-$1-of-$N"; else echo "$ROOT/shard-$1"; fi; }
if [ -n "$decide" ]; then merged="$ROOT/decide"; else merged="$ROOT/merged"; fi
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # one shard, as a task of the array
  exec "$ISOJAM" audit "$@" --shard "$SLURM_ARRAY_TASK_ID/$N" --out "$(shard_out "$SLURM_ARRAY_TASK_ID")"
fi
shards=()
for k in $(seq 1 "$N"); do
  shards+=("$(shard_dir "$k")")
done
if [ -n "${LOCAL:-}" ]; then
  pids=()
  for k in $(seq 1 "$N"); do
    "$ISOJAM" audit "$@" --shard "$k/$N" --out "$(shard_out "$k")" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do
    wait "$pid"
  done
  exec "$ISOJAM" report --from "${shards[@]}" --out "$merged"
fi
job=$(sbatch --parsable --array="1-$N" "$0" "$N" "$ROOT" "$@")
merge=$(printf '%q ' "$ISOJAM" report --from "${shards[@]}" --out "$merged")
sbatch --dependency="afterok:${job%%;*}" --job-name=isojam-audit-merge \
  --output=isojam-merge-%j.out --wrap "$merge"
echo "submitted the $N shards (job $job) and their merge -> $merged"
