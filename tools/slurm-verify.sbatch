#!/bin/bash
# One shard of a verification suite per Slurm array task (README.md, "Verify").
# From the repository root, for a suite in K shards:
#   sbatch --array=0-$((K - 1)) --wait tools/slurm-verify.sbatch SUITE K
#   build/bin/walker verify merge shards/* --out OUT
#SBATCH --job-name=walker-verify
#SBATCH --output=walker-verify-%A_%a.log
#SBATCH --cpus-per-task=1
set -euo pipefail
suite=$1
shards=$2
"${WALKER:-build/bin/walker}" verify --suite "$suite" --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$shards" --out "shards/$SLURM_ARRAY_TASK_ID"
