#!/usr/bin/env bash
# Remake tests/reference/textures/ (test images and Mitsuba 3's values of its `bitmap` and
# `checkerboard` textures on them, expected.json) and tests/reference/uv/ (Mitsuba's texture
# coordinates and tangents on each shape, expected.json), which tests/reference_textures.rs
# and tests/reference_uv.rs compare caustic with. CI never runs this: the outputs are committed.
#
#   tests/reference/textures.sh
#
# Environment: as make_references.sh (CAUSTIC_VENV, CAUSTIC_MITSUBA_VERSION). The scalar_rgb
# variant is used: these are single lookups, not renders.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
log() { echo "textures: $*" >&2; }
variant_wanted=scalar_rgb
# shellcheck source=mitsuba_env.sh
CAUSTIC_MITSUBA_VARIANT="$variant_wanted" source "$here/mitsuba_env.sh"
mitsuba_env || exit 1

"$py" "$here/textures.py" scalar_rgb
"$py" "$here/shape_uv.py" scalar_rgb
