#!/usr/bin/env bash
# Submits a render split over a Slurm cluster: a job array of TASKS tasks, each rendering its
# share of PASSES passes of SCENE as a part in OUTDIR (a folder every node sees), and a merge
# job that runs once every task has succeeded (--dependency=afterok) and writes
# OUTDIR/image.exr and OUTDIR/error.exr.
#
#   deploy/slurm/submit.sh [-c CPUS] SCENE OUTDIR PASSES TASKS [caustic render options...]
#
#   -c CPUS   cores per task (default 1); the task renders with that many threads
#
# For example, 1024 passes of a scene over 64 tasks of 8 cores each:
#   deploy/slurm/submit.sh -c 8 scenes/seed-spheres-pbr.toml /shared/run1 1024 64 \
#     --integrator progressive --width 1920 --height 1080
#
# Partition, account, time limit, memory: sbatch's own environment variables (SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT, SBATCH_MEM_PER_CPU, ...) reach both jobs. The binary is
# $CAUSTIC, else `caustic` on PATH, else this checkout's target/release/caustic; it must be on a
# path the nodes see, as must SCENE if it is a file (a built-in scene name needs no file).
#
# OUTDIR must hold no parts yet (one folder per render). It gets run.env (what the tasks run,
# so that deploy/slurm/rerun.sh re-runs a task exactly), jobs (the job ids) and logs/.
# If a task fails, the merge job is cancelled (--kill-on-invalid-dep); re-run the failed
# tasks with deploy/slurm/rerun.sh OUTDIR INDICES, which submits them and a new merge.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
deploy=$(dirname "$here")
cpus=1
while getopts c: opt; do
  case $opt in
    c) cpus=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ "$#" -lt 4 ]; then
  echo "usage: submit.sh [-c CPUS] SCENE OUTDIR PASSES TASKS [caustic render options...]" >&2
  exit 2
fi
scene=$1 outdir=$2 passes=$3 tasks=$4
shift 4
render_args=("$@")

whole='^[1-9][0-9]*$'
for v in "$cpus" "$passes" "$tasks"; do
  [[ $v =~ $whole ]] || { echo "submit.sh: expected a positive whole number, found '$v'" >&2; exit 2; }
done
if [ "$tasks" -gt "$passes" ]; then
  echo "submit.sh: $tasks tasks for $passes passes: every task needs at least one pass" >&2
  exit 2
fi

caustic=${CAUSTIC:-$(command -v caustic || true)}
if [ -z "$caustic" ] && [ -x "$deploy/../target/release/caustic" ]; then
  caustic=$deploy/../target/release/caustic
fi
if [ -z "$caustic" ] || [ ! -x "$caustic" ]; then
  echo "submit.sh: no caustic binary: set CAUSTIC, put caustic on PATH, or cargo build --release" >&2
  exit 2
fi
caustic=$(cd "$(dirname "$caustic")" && pwd)/$(basename "$caustic")
# A scene file is named by its absolute path (the tasks may start elsewhere); anything else
# is a built-in scene's name, which caustic checks.
if [ -f "$scene" ]; then
  scene=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
fi

mkdir -p "$outdir/logs"
outdir=$(cd "$outdir" && pwd)
shopt -s nullglob
existing=()
for f in "$outdir"/part-*.exr; do
  [ ! -f "$f" ] || existing+=("$f")
done
if [ "${#existing[@]}" -gt 0 ]; then
  echo "submit.sh: $outdir already holds parts (${existing[0]}, ...): use a new folder, or" \
    "deploy/slurm/rerun.sh $outdir INDICES to re-run tasks of that render" >&2
  exit 2
fi

# Fail now, on the submitting machine, rather than in every task: the scene must load and
# the options must parse. The check renders the first pass at 1x1 pixel (the options with
# their --width and --height left out) and throws it away.
check=()
while [ "$#" -gt 0 ]; do
  case $1 in
    --width | --height)
      if [ "$#" -ge 2 ]; then shift 2; else check+=("$1") && shift; fi
      ;;
    --width=* | --height=*) shift ;;
    *) check+=("$1") && shift ;;
  esac
done
set -- "${render_args[@]}"
if ! "$caustic" render "$scene" --passes "$passes" "${check[@]}" --pass-range 0..1 \
  -o "$outdir/.check.exr" --width 1 --height 1 >/dev/null 2>"$outdir/logs/check.err"; then
  cat "$outdir/logs/check.err" >&2
  echo "submit.sh: the render command fails on this machine; nothing submitted" >&2
  exit 2
fi
rm -f "$outdir/.check.exr"

{
  echo "# Written by deploy/slurm/submit.sh: what every task of this render runs."
  printf 'export CAUSTIC=%q\n' "$caustic"
  printf 'CAUSTIC_DEPLOY=%q\n' "$deploy"
  printf 'SCENE=%q\n' "$scene"
  printf 'PASSES=%q\n' "$passes"
  printf 'TASKS=%q\n' "$tasks"
  printf 'CPUS=%q\n' "$cpus"
  printf 'RENDER_OPTIONS=('
  printf ' %q' "$@"
  printf ' )\n'
} >"$outdir/run.env"

# shellcheck source=deploy/slurm/jobs.sh
source "$here/jobs.sh"
submit_render_and_merge "$outdir" "0-$((tasks - 1))" "$cpus"
echo "submitted: render array job $array ($tasks tasks of $passes passes), merge job $merge"
echo "result: $outdir/image.exr; logs: $outdir/logs/"
