#!/bin/bash
# A rotordyn parameter study as a SLURM job array: array task i runs shard i of N.
#
#   N=8
#   jid=$(sbatch --parsable --array=1-$N study.sbatch study.toml /shared/out $N)
#   sbatch --dependency=afterok:$jid --kill-on-invalid-dep=yes merge.sbatch /shared/out
#
# N is given explicitly (never taken from the array size: a resubmitted single task,
# `sbatch --array=3 study.sbatch study.toml /shared/out 8`, sees an array of one).
# Extra arguments after N go to `rotordyn study` (e.g. --config case.toml --set key=value).
# Size the shards to minutes of work: the scheduler starts array tasks seconds apart.
# OUT must be a folder every node sees; each task writes its points into OUT/points/ and its
# shard file OUT/shard-000i-of-000N.json (atomically), and `merge.sbatch` the study's files.
#
#SBATCH --job-name=rotordyn-study
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=rotordyn-study-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=1-N study.sbatch STUDY.toml OUT_DIR N [rotordyn study options…]" >&2
  exit 2
fi
study=$1 out=$2 shards=$3
shift 3
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N}"
# ROTORDYN: the binary (default: rotordyn on PATH); one thread per allocated CPU
exec "${ROTORDYN:-rotordyn}" study "$study" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
