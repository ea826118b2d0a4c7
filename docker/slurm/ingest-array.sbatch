#!/bin/bash
# A partitioned ingest (docs/scale.md) as a Slurm job array: one array task per part, on any node
# that mounts the output's parent folder (NFS, Lustre, GPFS). The plan runs first, the finish
# after every task succeeded:
#   voxel ingest DEM --out DIR --parts 64 --plan
#   jid=$(sbatch --parsable --array=0-63 docker/slurm/ingest-array.sbatch DEM DIR 64)
#   sbatch --dependency=afterok:$jid --wrap "voxel ingest DEM --out DIR --parts 64 --finish"
# Extra ingest options go after the three arguments and must be the plan's.
#SBATCH --job-name=voxel-ingest
#SBATCH --cpus-per-task=2
#SBATCH --mem=3G
#SBATCH --time=02:00:00
#SBATCH --requeue
set -euo pipefail
dem=$1 out=$2 parts=$3
shift 3
exec "${VOXEL:-voxel}" ingest "$dem" --out "$out" --parts "$parts" --part "$SLURM_ARRAY_TASK_ID" "$@"
