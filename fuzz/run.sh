#!/usr/bin/env bash
# The recorded fuzzing run (docs/reliability.md): every target for RUNS executions (default
# 1 100 000) or SECONDS seconds (default: no limit), whichever comes first, from the committed
# corpus and the seeds, with a 1 s timeout, a 1 GiB allocation limit and a 2 GiB resident
# limit. PARALLEL=1 runs the targets side by side. Logs in fuzz/logs/ (not kept); new inputs
# go to fuzz/corpus/ (minimise with `cargo fuzz cmin` before committing).
#   fuzz/run.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
RUNS=${RUNS:-1100000}
SECONDS_LIMIT=${SECONDS:-0}
PARALLEL=${PARALLEL:-0}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(toml_scene mitsuba_xml pbrt_scene obj ply exr pfm merge_part vol)
fi
export RUSTC_BOOTSTRAP=1 # cargo-fuzz passes -Z flags; the stable toolchain takes them so
# A panic aborts at once: with RUST_BACKTRACE=1 its backtrace takes seconds to symbolise under
# ASan, and the crash is reported as a 1 s timeout (ASan prints the stack either way).
export RUST_BACKTRACE=0
mkdir -p logs
cargo +stable fuzz build -a
# The built targets are run directly, so that editing the sources meanwhile rebuilds nothing.
bin=target/x86_64-unknown-linux-gnu/release
one() {
  local t=$1
  mkdir -p "corpus/$t" "seeds/$t" "artifacts/$t"
  echo "== $t: $RUNS runs"
  if "$bin/$t" -artifact_prefix="artifacts/$t/" "corpus/$t" "seeds/$t" \
    -runs="$RUNS" -max_total_time="$SECONDS_LIMIT" -timeout=1 -malloc_limit_mb=1024 \
    -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -close_fd_mask=3 \
    >"logs/$t.log" 2>&1; then
    echo "$t: $(grep -E "stat::number_of_executed_units" "logs/$t.log")"
  else
    echo "$t: the fuzzer stopped (crash, timeout or limit): see fuzz/logs/$t.log and fuzz/artifacts/$t/"
  fi
}
for t in "${targets[@]}"; do
  if [ "$PARALLEL" = 1 ]; then one "$t" & else one "$t"; fi
done
wait
