#!/usr/bin/env bash
# One array task: renders shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT of the manifest.
# Submit with submit.sh (it sets MANIFEST, OUT and TESSERA); --cpus-per-task maps to --threads.
#SBATCH --job-name=tessera-batch
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
: "${MANIFEST:?set MANIFEST}" "${OUT:?set OUT}"
TESSERA=${TESSERA:-tessera}
exec "$TESSERA" batch "$MANIFEST" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT" --quiet
