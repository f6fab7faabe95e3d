#!/usr/bin/env bash
# Runs after the array (dependency afterany): checks every output against its checksum, merges
# the shard summaries and writes $OUT/index.json. Fails if any job is missing or corrupt, so a
# resubmission of the array re-renders exactly those (finished jobs are skipped).
#SBATCH --job-name=tessera-verify
#SBATCH --output=%x-%j.log
set -euo pipefail
: "${MANIFEST:?set MANIFEST}" "${OUT:?set OUT}"
TESSERA=${TESSERA:-tessera}
"$TESSERA" batch "$MANIFEST" --out "$OUT" --verify
