#!/usr/bin/env bash
#SBATCH --job-name=caustic-render
# One task of the job array that deploy/slurm/submit.sh submits: renders the passes of task
# $SLURM_ARRAY_TASK_ID as a part in OUTDIR, with the scene, pass count and options recorded in
# OUTDIR/run.env (the same for a first run and for a re-run, so a re-run writes the same part).
#
#   sbatch --array=0-(TASKS-1) --cpus-per-task=C deploy/slurm/render.sbatch OUTDIR
#
# On the time limit Slurm sends SIGTERM: caustic then writes the part of the passes it has
# finished and exits 3, the task fails, the merge is cancelled, and a merge by hand names the
# passes still missing. Re-run the task (deploy/slurm/rerun.sh) to render its whole range.
set -euo pipefail
outdir=${1:?usage: sbatch --array=... render.sbatch OUTDIR}
# shellcheck source=/dev/null
source "$outdir/run.env"
: "${SLURM_ARRAY_TASK_ID:?render.sbatch is a job-array script: submit it with --array}"
exec "$CAUSTIC_DEPLOY/bin/render-task" "$SCENE" "$outdir" "$PASSES" "$TASKS" \
  "$SLURM_ARRAY_TASK_ID" --threads "${SLURM_CPUS_PER_TASK:-$CPUS}" "${RENDER_OPTIONS[@]}"
