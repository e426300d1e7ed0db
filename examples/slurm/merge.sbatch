#!/bin/bash
# Merges the shards of a rotordyn study (see study.sbatch): submit it with
#   sbatch --dependency=afterok:<array job id> --kill-on-invalid-dep=yes merge.sbatch OUT_DIR
# It fails (exit 2, listing them) while a shard is missing or duplicated, or belongs to another
# study; then rerun the missing shard and submit the merge again.
#
#SBATCH --job-name=rotordyn-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=rotordyn-merge-%j.out
set -euo pipefail
exec "${ROTORDYN:-rotordyn}" merge "${1:?usage: sbatch merge.sbatch OUT_DIR}"
