#!/usr/bin/env bash
# A test of deploy/slurm/ on a real Slurm: a one-node cluster on this machine.
#
#   deploy/slurm/test-local.sh        (as root; .ci/run runs it)
#
# It installs Slurm and munge from Debian's packages (if missing), creates a munge key and
# starts munged on a private socket, writes a slurm.conf with one node of this machine's cores
# (`slurmd -C`), starts slurmctld and slurmd, and then, through deploy/slurm/submit.sh:
#
#   1. renders a shipped scene as a job array of 4 tasks plus the merge job, waits (with a
#      timeout) and checks that the merged image is the single-process render of the same
#      passes;
#   2. makes one task of a second submission fail (its part's path is taken by a folder):
#      checks that the merge job is cancelled, that a merge of the parts there are exits 2
#      naming the missing passes and writes nothing, and that deploy/slurm/rerun.sh re-runs
#      the task into a part byte-identical to the first submission's and merges the image;
#   3. stops one task of a third submission with SIGTERM (what Slurm sends at a time limit or
#      a preemption): checks that it exits 3 leaving the part of the passes it finished, that
#      the merge job is cancelled and a merge by hand exits 2 naming the passes it lacks, and
#      that rerun.sh renders its whole range again and the merge then holds every pass.
#
# Every daemon it started is stopped on exit (trap). If the daemons cannot start here it says
# why, with their logs, and exits 1; there is no stand-in scheduler.
#
# The configuration that runs in a container without systemd or cgroup delegation (as CI's
# machine): ProctrackType=proctrack/linuxproc, TaskPlugin=task/none, no accounting,
# SlurmUser=root, select/cons_tres with CR_Core, every path and both ports private to this run
# (docs/distributed.md).
#
# Environment: CAUSTIC (the binary; default: cargo build --release and target/release/caustic),
# TIMEOUT (seconds to wait for each submission, default 300), KEEP=1 keeps the work folder.
set -euo pipefail
# The daemons are in /usr/sbin, which a user's PATH (kept through sudo below) may lack.
export PATH=$PATH:/usr/sbin:/sbin

repo=$(cd "$(dirname "$0")/../.." && pwd)
timeout=${TIMEOUT:-300}
# --- say, fail and the binary (built as the caller, before any sudo) -------------------------
test_name=test-local
# shellcheck source=../testing.sh
. "$repo/deploy/testing.sh"
[ -x "$CAUSTIC" ] || fail "no caustic binary at $CAUSTIC"
CAUSTIC=$(cd "$(dirname "$CAUSTIC")" && pwd)/$(basename "$CAUSTIC")
export CAUSTIC

# --- Root: apt-get and slurmd need it ----------------------------------------------------------
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    say "not root: running again under sudo"
    exec sudo -n env CAUSTIC="$CAUSTIC" TIMEOUT="$timeout" KEEP="${KEEP:-0}" PATH="$PATH" \
      bash "$0" "$@"
  fi
  say "CANNOT RUN: not root and no password-less sudo; installing Slurm and starting slurmd" \
    "(which runs every job as its user) need root"
  exit 77
fi

# --- Packages --------------------------------------------------------------------------------
need=()
for cmd in munged slurmctld slurmd sbatch; do
  command -v "$cmd" >/dev/null || need=(slurmctld slurmd slurm-client munge)
done
if [ "${#need[@]}" -gt 0 ]; then
  say "installing ${need[*]} from Debian's packages"
  export DEBIAN_FRONTEND=noninteractive
  # The packages must not start their daemons with the system's configuration (there is none,
  # and a failed start fails the install where no init system runs): what Debian's container
  # images do, for the install only, if this machine has no policy of its own.
  policy=/usr/sbin/policy-rc.d added_policy=
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' >"$policy" && chmod 755 "$policy" && added_policy=1
  fi
  installed=1
  timeout 600 apt-get update -qq || installed=0
  [ "$installed" = 0 ] ||
    timeout 600 apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null ||
    installed=0
  [ -z "$added_policy" ] || rm -f "$policy"
  [ "$installed" = 1 ] || fail "apt-get could not install ${need[*]}"
fi
say "$(slurmctld -V), munge $(munged -V 2>&1 | awk '{print $1; exit}')"

# --- A private cluster: folders, munge, slurm.conf ---------------------------------------
work=$(mktemp -d /tmp/caustic-slurm.XXXXXX)
chmod 755 "$work"
pids=()
munge_socket=$work/munge/munge.socket
cleanup() {
  local code=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$work/slurmctld.ready" ]; then
    mapfile -t left < <(squeue -h -o %A 2>/dev/null)
    [ "${#left[@]}" -eq 0 ] || scancel --quiet --full "${left[@]}" 2>/dev/null
  fi
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  if [ -S "$munge_socket" ]; then
    munged --stop --socket="$munge_socket" >/dev/null 2>&1
  fi
  if [ "$code" -ne 0 ] || [ "${KEEP:-0}" = 1 ]; then
    say "work folder kept: $work"
  else
    rm -rf "$work"
  fi
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# munged refuses a key or socket folder others can write, and runs as its own user.
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
chown -R munge:munge "$work/munge"
chmod 755 "$work/munge"
if ! runuser -u munge -- munged --socket="$munge_socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed"; then
  cat "$work/munge/munged.log" >&2 || true
  fail "munged did not start (its log is above)"
fi
munge -S "$munge_socket" -n | unmunge -S "$munge_socket" >/dev/null ||
  fail "munged started but does not sign and check a credential"

# Two free ports on the loopback (a system Slurm, if any, keeps 6817 and 6818).
free_port() {
  local p
  for p in $(seq "$1" "$(($1 + 200))"); do
    if ! (: </dev/tcp/127.0.0.1/"$p") 2>/dev/null; then
      echo "$p"
      return
    fi
  done
  fail "no free port from $1"
}
ctld_port=$(free_port 16817)
slurmd_port=$(free_port $((ctld_port + 1)))

node=$(uname -n)
node=${node%%.*}
# This machine as slurmd sees it: CPUs, sockets, cores, threads, memory.
hardware=$(slurmd -C | head -1 | sed -e 's/^NodeName=[^ ]* //')
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<CONF
# Generated by deploy/slurm/test-local.sh: a one-node cluster of this machine.
ClusterName=caustic-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
MailProg=/bin/true
# No cgroups: processes tracked by their parent, no CPU binding, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 $hardware State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
say "slurm.conf: node $node ($hardware), ports $ctld_port/$slurmd_port, in $work"

# --- Daemons -------------------------------------------------------------------------------
why_not() {
  say "the daemons' logs:"
  tail -n 30 "$work"/log/*.log "$work"/log/*.out >&2 2>/dev/null || true
  fail "$1"
}
slurmctld -D -c -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=("$!")
for _ in $(seq 100); do
  scontrol ping 2>/dev/null | grep -q UP && break
  kill -0 "${pids[0]}" 2>/dev/null || why_not "slurmctld exited at start"
  sleep 0.2
done
scontrol ping | grep -q UP || why_not "slurmctld does not answer scontrol ping"
touch "$work/slurmctld.ready"
slurmd -D -N "$node" -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
pids+=("$!")
state=
for _ in $(seq 150); do
  kill -0 "${pids[1]}" 2>/dev/null || why_not "slurmd exited at start"
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] ||
  why_not "node $node is '$state', not idle, after 30 s: $(scontrol show node "$node" | grep -o 'Reason=.*')"
say "slurmctld and slurmd up; node $node idle"

# --- Helpers ---------------------------------------------------------------------------------
job_state() { scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | paste -sd, -; }
# Waits until job $1 (every task of an array) has ended; prints its state(s).
wait_job() {
  local deadline=$((SECONDS + timeout)) s
  while :; do
    s=$(job_state "$1")
    case $s in
      *PENDING* | *RUNNING* | *CONFIGURING* | *COMPLETING* | "") ;;
      *) echo "$s"; return ;;
    esac
    [ "$SECONDS" -lt "$deadline" ] || { squeue >&2; fail "job $1 still '$s' after $timeout s"; }
    sleep 0.5
  done
}
jobs_of() { awk -v k="$2" '$1 == k { id = $2 } END { print id }' "$1/jobs"; }
# The merged image equals the single run: see docs/distributed.md for why this comparison.
same_image() {
  local c rmse ratio pixels
  c=$("$CAUSTIC" compare "$1" "$2" --json)
  value() { grep -o "\"$1\":[^,}]*" <<<"$c" | cut -d: -f2; }
  rmse=$(value relative_rmse) ratio=$(value mean_ratio) pixels=$(value pixels)
  say "$(basename "$1") against the single run: relative RMSE $rmse, mean ratio $ratio, $pixels pixels"
  awk -v r="$rmse" -v m="$ratio" 'BEGIN { d = m - 1; exit !(r <= 1e-6 && d <= 1e-6 && -d <= 1e-6) }'
}

# After a refused merge that wrote no image: re-runs task $2 of the submission in $1 through
# deploy/slurm/rerun.sh and waits for the merge it queues (left in $array and $merge), which
# must complete.
rerun_and_merge() {
  [ ! -e "$1/image.exr" ] || fail "the refused merge wrote an image"
  "$repo/deploy/slurm/rerun.sh" "$1" "$2" >&2
  array=$(jobs_of "$1" render) merge=$(jobs_of "$1" merge)
  local s
  s=$(wait_job "$merge")
  say "re-run of task $2: render $array: $(job_state "$array"); merge $merge: $s"
  [ "$s" = COMPLETED ] || { cat "$1"/logs/* >&2; fail "merge after the re-run ended $s"; }
}

# A shipped scene, tiny: 8 progressive passes of 64x48 in 4 tasks of 2 passes.
scene=seed-spheres-pbr
passes=8
tasks=4
options=(--integrator progressive --width 64 --height 48 --photons-per-pass 4000)
submit=$repo/deploy/slurm/submit.sh

# --- 1. The array render and its merge ---------------------------------------------------
run1=$work/run1
start=$SECONDS
"$submit" "$scene" "$run1" "$passes" "$tasks" "${options[@]}" >&2
array=$(jobs_of "$run1" render) merge=$(jobs_of "$run1" merge)
s=$(wait_job "$merge")
say "run 1: render $array: $(job_state "$array"); merge $merge: $s; $((SECONDS - start)) s"
[ "$s" = COMPLETED ] || { cat "$run1"/logs/* >&2; fail "merge job $merge ended $s"; }
[ "$(job_state "$array")" = COMPLETED ] || fail "render tasks ended $(job_state "$array")"
grep -h '^render-task' "$run1"/logs/render-*.out >&2
cat "$run1"/logs/merge-*.out >&2
"$CAUSTIC" render "$scene" --passes "$passes" --pass-range "0..$passes" "${options[@]}" \
  -o "$work/single.exr" >/dev/null
same_image "$run1/image.exr" "$work/single.exr" ||
  fail "the merged image is not the single-process render of the same passes"

# --- 2. A failed task, the refused merge, the re-run ----------------------------------------
run2=$work/run2
mkdir -p "$run2/part-00000004-00000006.exr" # task 2 cannot rename its part into place
"$submit" "$scene" "$run2" "$passes" "$tasks" "${options[@]}" >&2
array=$(jobs_of "$run2" render) merge=$(jobs_of "$run2" merge)
s=$(wait_job "$merge")
say "run 2: render $array: $(job_state "$array"); merge $merge: $s"
[ "$s" = CANCELLED ] || fail "the merge after a failed task ended '$s', not CANCELLED"
scontrol show job "$merge" -o | grep -q 'Reason=DependencyNeverSatisfied' ||
  fail "merge job $merge was not cancelled for its dependency"
failed=$(scontrol show job "$array" -o | grep 'JobState=FAILED' | grep -o 'ArrayTaskId=[0-9]*')
[ "$failed" = ArrayTaskId=2 ] || fail "expected task 2 alone to fail, found '$failed'"
rmdir "$run2/part-00000004-00000006.exr"
# The merge, by hand through Slurm, of the three parts there are.
m=$(sbatch --parsable --output="$run2/logs/merge-by-hand.out" "$repo/deploy/slurm/merge.sbatch" "$run2")
s=$(wait_job "$m")
code=$(scontrol show job "$m" -o | grep -o 'ExitCode=[0-9:]*')
say "merge of 3 of 4 parts: $s, $code: $(grep error "$run2/logs/merge-by-hand.out")"
if [ "$s" != FAILED ] || [ "$code" != ExitCode=2:0 ]; then
  fail "the merge with a part missing ended $s $code, not FAILED with exit code 2"
fi
grep -q 'passes 4..6 are missing' "$run2/logs/merge-by-hand.out" || fail "the merge did not name passes 4..6"
rerun_and_merge "$run2" 2
cmp "$run2/part-00000004-00000006.exr" "$run1/part-00000004-00000006.exr" ||
  fail "the re-run task's part differs from the first submission's"
say "the re-run part is byte-identical to the first submission's"
same_image "$run2/image.exr" "$work/single.exr" || fail "the image after the re-run is not the single run"

# --- 3. A task stopped by SIGTERM (a time limit, a preemption), then re-run ----------------
# 2 tasks of 200 passes of 320x240 (36 ms a pass on 2 threads here, 7 s a task; a CI machine
# ran 20 such passes in under the second the test waits, so the task is made long enough for
# a machine several times faster): task 1 gets SIGTERM a second after it starts rendering, as
# Slurm sends at a time limit or a preemption.
run3=$work/run3
passes3=400
half3=$((passes3 / 2))
options3=(--integrator progressive --width 320 --height 240 --photons-per-pass 4000)
"$submit" "$scene" "$run3" "$passes3" 2 "${options3[@]}" >&2
array=$(jobs_of "$run3" render) merge=$(jobs_of "$run3" merge)
deadline=$((SECONDS + timeout))
until grep -qs '^render-task' "$run3/logs/render-${array}_1.out"; do
  [ "$SECONDS" -lt "$deadline" ] || fail "task 1 of job $array did not start in $timeout s"
  sleep 0.2
done
sleep 1
scancel --signal=TERM --full "${array}_1"
s=$(wait_job "$merge")
task1=$(scontrol show job "${array}_1" -o)
code=$(grep -o 'ExitCode=[0-9:]*' <<<"$task1")
say "run 3: task 1 after SIGTERM: $(grep -o 'JobState=[A-Z_]*' <<<"$task1"), $code;" \
  "$(grep -h '^caustic: interrupted' "$run3/logs/render-${array}_1.out")"
[ "$code" = ExitCode=3:0 ] ||
  fail "task 1 ended $code, not 3 (interrupted, the passes done written): signalled too late?"
[ "$s" = CANCELLED ] || fail "the merge after a stopped task ended '$s', not CANCELLED"
# Its part holds the passes it finished, half3..K, under the name of its whole range.
part=$(printf '%s/part-%08d-%08d.exr' "$run3" "$half3" "$passes3")
[ -f "$part" ] || fail "the stopped task left no part $part"
if "$CAUSTIC" merge "$run3"/part-*.exr -o "$run3/image.exr" 2>"$run3/logs/merge-stopped.err"; then
  fail "the merge of a stopped task's part succeeded"
else
  code=$?
fi
missing=$(grep -o "passes [0-9]*\\.\\.$passes3 are missing" "$run3/logs/merge-stopped.err" || true)
say "merge with the stopped part: exit $code: $(head -1 "$run3/logs/merge-stopped.err")"
if [ "$code" -ne 2 ] || [ -z "$missing" ] || [ "$missing" = "passes $half3..$passes3 are missing" ]; then
  fail "the merge did not refuse with exit 2 naming the passes the stopped task lacks"
fi
rerun_and_merge "$run3" 1
grep -q "\"pass_range\":\\[0,$passes3\\]" "$run3"/logs/merge-"$merge".out ||
  fail "the merge after the re-run does not hold passes 0..$passes3"

say "passed: 4-task array + afterok merge = single-process render; failed task -> merge" \
  "cancelled, merge by hand exit 2 naming 4..6, re-run part byte-identical; SIGTERM'd task" \
  "-> exit 3, its part refused (${missing}), re-run merged 0..$passes3; $SECONDS s in all"
