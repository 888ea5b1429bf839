#!/usr/bin/env bash
# Make the Mitsuba 3 reference images tests/reference/<name>.exr (+ <name>.json) from
# tests/reference/<name>.xml with the `ptracer` integrator. See README.md.
#
#   tests/reference/make_references.sh [--force] [--budget SECONDS] [--spp N] [scene.xml ...]
#
# Scenes whose EXR is newer than their XML are skipped unless --force.
# Environment:
#   CAUSTIC_VENV             virtual environment (default ~/.cache/caustic-mitsuba-venv)
#   CAUSTIC_MITSUBA_VERSION  pip version of mitsuba (default 3.9.1, the one the EXRs were made with)
#   CAUSTIC_MITSUBA_VARIANT  variant (default llvm_ad_rgb; scalar_rgb is used if LLVM does not work)
#   DRJIT_LIBLLVM_PATH       libLLVM shared library for the llvm_* variants (found or installed if unset)
# CI never runs this script: the EXRs are committed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
log() { echo "make_references: $*" >&2; }

# 1. Python virtual environment with mitsuba + numpy (outside the repository);
# 2. libLLVM for the llvm_* variants, probed, with scalar_rgb as the fallback (mitsuba_env.sh).
# shellcheck source=mitsuba_env.sh
source "$here/mitsuba_env.sh"
mitsuba_env || exit 1

# 3. Render.
exec "$py" "$here/render_references.py" --variant "$variant" "$@"
