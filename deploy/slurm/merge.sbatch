#!/usr/bin/env bash
#SBATCH --job-name=caustic-merge
# The merge job of a render submitted by deploy/slurm/submit.sh: merges OUTDIR's parts into
# OUTDIR/image.exr and OUTDIR/error.exr. submit.sh starts it only after every task succeeded
# (--dependency=afterok); run by hand (sbatch merge.sbatch OUTDIR, or deploy/bin/merge-parts),
# it fails with exit code 2 naming any passes no part holds, and writes nothing.
#
# Memory: the merge holds one part and a double-precision accumulator, whatever the number of
# parts: about 0.5 GB for 1920x1080 (docs/distributed.md).
set -euo pipefail
outdir=${1:?usage: sbatch merge.sbatch OUTDIR}
# shellcheck source=/dev/null
source "$outdir/run.env"
exec "$CAUSTIC_DEPLOY/bin/merge-parts" "$outdir" "$PASSES"
