#!/usr/bin/env bash
# Peer comparison: time for caustic (progressive) and for Mitsuba 3 (ptracer, path) to reach
# 10 %, 5 % and 2 % relative RMSE against converged references, scene by scene. See README.md.
#
#   bench/peer/run.sh [--quick] [--scenes seed,cbox] [--json FILE] [--plots DIR] [...]   (--help: all options)
#
# Sets up Mitsuba 3 in a virtual environment (tests/reference/mitsuba_env.sh, shared with
# make_references.sh; same environment variables: CAUSTIC_VENV, CAUSTIC_MITSUBA_VERSION,
# CAUSTIC_MITSUBA_VARIANT, DRJIT_LIBLLVM_PATH) and skips, exiting 0, where it cannot; adds
# matplotlib to it for the plots; builds caustic (cargo build --release) and runs peer.py.
# References are cached in $CAUSTIC_PEER_CACHE (default ~/.cache/caustic-peer).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
log() { echo "peer: $*" >&2; }

for a in "$@"; do
    case "$a" in -h|--help) exec python3 "$here/peer.py" --help ;; esac
done

# shellcheck source=../../tests/reference/mitsuba_env.sh
source "$repo/tests/reference/mitsuba_env.sh"
if ! mitsuba_env; then
    log "skipped: Mitsuba 3 could not be installed into $venv (see the messages above)"
    exit 0
fi

if ! "$py" -c 'import matplotlib' 2>/dev/null; then
    log "installing matplotlib into $venv (for the plots)"
    "$py" -m pip install --quiet matplotlib || log "matplotlib could not be installed: --plots will fail"
fi

log "building caustic (cargo build --release)"
(cd "$repo" && cargo build --release --quiet)

exec "$py" "$here/peer.py" --variant "$variant" --caustic "$repo/target/release/caustic" "$@"
