# Sourced by deploy/slurm/submit.sh and deploy/slurm/rerun.sh, which submit the same two jobs:
#
#   submit_render_and_merge OUTDIR INDICES CPUS
#
# submits the render tasks INDICES (a job-array index list, as sbatch --array takes it) of
# OUTDIR with CPUS cpus each, then the merge job once they have all succeeded; records both
# in OUTDIR/jobs and leaves their ids in $array and $merge.
submit_render_and_merge() {
  local outdir=$1 indices=$2 cpus=$3
  local here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  array=$(sbatch --parsable --job-name=caustic-render --array="$indices" \
    --cpus-per-task="$cpus" --output="$outdir/logs/render-%A_%a.out" \
    "$here/render.sbatch" "$outdir")
  array=${array%%;*}
  merge=$(sbatch --parsable --job-name=caustic-merge --dependency="afterok:$array" \
    --kill-on-invalid-dep=yes --output="$outdir/logs/merge-%j.out" \
    "$here/merge.sbatch" "$outdir")
  merge=${merge%%;*}
  printf 'render %s\nmerge %s\n' "$array" "$merge" >>"$outdir/jobs"
}
