#!/usr/bin/env bash
# Peer comparison: time for caustic and for Mitsuba 3's ptracer to reach 10 %, 5 % and 2 %
# relative RMSE on the physically based seed scene against a converged reference. See README.md.
#
#   bench/peer/run.sh [--quick] [--json FILE] [--reference-seconds S] [...]   (--help: all options)
#
# Sets up Mitsuba 3 in a virtual environment (tests/reference/mitsuba_env.sh, shared with
# make_references.sh; same environment variables: CAUSTIC_VENV, CAUSTIC_MITSUBA_VERSION,
# CAUSTIC_MITSUBA_VARIANT, DRJIT_LIBLLVM_PATH) and skips, exiting 0, where it cannot; builds
# caustic (cargo build --release) and runs peer.py. References are cached in
# $CAUSTIC_PEER_CACHE (default ~/.cache/caustic-peer).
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

log "building caustic (cargo build --release)"
(cd "$repo" && cargo build --release --quiet)

exec "$py" "$here/peer.py" --variant "$variant" --caustic "$repo/target/release/caustic" "$@"
