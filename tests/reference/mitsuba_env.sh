# Sourced (not run) by make_references.sh and bench/peer/run.sh: sets up Mitsuba 3 in a virtual
# environment. After `mitsuba_env` returns 0:
#   py        the virtual environment's python (with mitsuba + numpy)
#   variant   the Mitsuba variant to use ($CAUSTIC_MITSUBA_VARIANT, default llvm_ad_rgb, or
#             scalar_rgb if LLVM does not work here)
#   DRJIT_LIBLLVM_PATH  exported, for the llvm_* variants
# It returns 1 (and the caller decides what that means) when the environment cannot be made.
# The caller defines log().
# Environment:
#   CAUSTIC_VENV             virtual environment (default ~/.cache/caustic-mitsuba-venv)
#   CAUSTIC_MITSUBA_VERSION  pip version of mitsuba (default 3.9.1, the one the EXRs were made with)
#   CAUSTIC_MITSUBA_VARIANT  variant (default llvm_ad_rgb; scalar_rgb is used if LLVM does not work)
#   DRJIT_LIBLLVM_PATH       libLLVM shared library for the llvm_* variants (found or installed if unset)

venv="${CAUSTIC_VENV:-$HOME/.cache/caustic-mitsuba-venv}"
mitsuba_version="${CAUSTIC_MITSUBA_VERSION:-3.9.1}"
variant="${CAUSTIC_MITSUBA_VARIANT:-llvm_ad_rgb}"

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else return 1; fi; }

# libLLVM for the llvm_* variants. Dr.Jit needs LLVM >= 15, but LLVM 15 (Debian 12's default
# libllvm15) aborts compiling Mitsuba 3.9's kernels ("Cannot select: fmaximum"); LLVM 19
# (Debian package libllvm19) works.
find_llvm() {
    local v f
    for v in 19 20 18 17 16; do
        for f in /usr/lib/x86_64-linux-gnu/libLLVM.so.$v.1 /usr/lib/x86_64-linux-gnu/libLLVM-$v.so \
                 /usr/lib/llvm-$v/lib/libLLVM.so.1 /usr/lib/llvm-$v/lib/libLLVM-$v.so \
                 /usr/lib/*-linux-gnu/libLLVM.so.$v.1 /usr/lib/*-linux-gnu/libLLVM-$v.so; do
            if [ -e "$f" ]; then echo "$f"; return 0; fi
        done
    done
    return 1
}

mitsuba_env() {
    # 1. Python virtual environment with mitsuba + numpy (outside the repository).
    if [ ! -x "$venv/bin/python" ]; then
        log "creating virtual environment $venv"
        if ! python3 -m venv "$venv"; then
            { as_root apt-get install -y python3-venv && python3 -m venv "$venv"; } || return 1
        fi
    fi
    py="$venv/bin/python"
    if [ "$("$py" -c 'import mitsuba; print(mitsuba.__version__)' 2>/dev/null || true)" != "$mitsuba_version" ]; then
        log "installing mitsuba==$mitsuba_version and numpy into $venv"
        "$py" -m pip install --quiet --upgrade pip || return 1
        "$py" -m pip install --quiet "mitsuba==$mitsuba_version" numpy || return 1
    fi

    # 2. libLLVM; probe the variant with a tiny render-like kernel; fall back to scalar_rgb.
    if [[ "$variant" == llvm_* ]]; then
        if [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
            if ! DRJIT_LIBLLVM_PATH="$(find_llvm)"; then
                log "no libLLVM >= 16 found; trying apt-get install libllvm19"
                if command -v apt-get >/dev/null && { as_root apt-get install -y -q libllvm19 >/dev/null \
                        || { as_root apt-get update -q >/dev/null && as_root apt-get install -y -q libllvm19 >/dev/null; }; }; then
                    DRJIT_LIBLLVM_PATH="$(find_llvm || true)"
                fi
            fi
        fi
        export DRJIT_LIBLLVM_PATH="${DRJIT_LIBLLVM_PATH:-}"
        if [ -z "$DRJIT_LIBLLVM_PATH" ] || ! "$py" - "$variant" >/dev/null 2>&1 <<'PY'
import sys, mitsuba as mi, drjit as dr
mi.set_variant(sys.argv[1])
x = dr.maximum(dr.arange(mi.Float, 100) * 0.5 - 3.0, 0.0)
dr.eval(x)
assert float(dr.sum(x)[0] if hasattr(dr.sum(x), "__getitem__") else dr.sum(x)) > 0
PY
        then
            log "variant $variant does not work here (DRJIT_LIBLLVM_PATH='${DRJIT_LIBLLVM_PATH}'); using scalar_rgb (much slower)"
            variant=scalar_rgb
        else
            log "using $variant with $DRJIT_LIBLLVM_PATH"
        fi
    fi
}
