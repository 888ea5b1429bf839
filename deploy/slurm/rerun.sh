#!/usr/bin/env bash
# Re-runs tasks of a render submitted by deploy/slurm/submit.sh, and a merge after them.
#
#   deploy/slurm/rerun.sh OUTDIR INDICES
#
# INDICES is a job-array index list as sbatch --array takes it: 3, or 1,5,9, or 4-7. A task
# runs what OUTDIR/run.env records (binary, scene, passes, split, options), and pass i
# depends only on the scene, its settings, the seed and i, so a re-run task writes its part
# again, byte for byte. Use it after a task failed (its merge job was then cancelled), was
# stopped by the time limit (its part holds only the passes it finished) or lost its part.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ "$#" -ne 2 ]; then
  echo "usage: rerun.sh OUTDIR INDICES   (INDICES as sbatch --array takes them: 3 or 1,5 or 4-7)" >&2
  exit 2
fi
outdir=$(cd "$1" && pwd) indices=$2
[ -f "$outdir/run.env" ] || { echo "rerun.sh: $outdir/run.env: not a folder of deploy/slurm/submit.sh" >&2; exit 2; }
# shellcheck source=/dev/null
source "$outdir/run.env"
# shellcheck source=deploy/slurm/jobs.sh
source "$here/jobs.sh"
submit_render_and_merge "$outdir" "$indices" "$CPUS"
echo "submitted: re-run of tasks $indices as array job $array, merge job $merge"
