#!/usr/bin/env bash
# Runs caustic over every Mitsuba 3 scene file under the folders given and sorts each into
# renders / refused / fails, with the first error line of each refusal, as docs/mitsuba.md's
# "Mitsuba's own scenes" does. It fetches nothing: the scenes (for example a checkout of
# Mitsuba's `mitsuba-data` repository, with the meshes and textures its scenes name) are yours.
#
#   tools/mitsuba_survey.sh [-b CAUSTIC] [-o REPORT.tsv] FOLDER...
#
# A scene is every `*.xml` below a FOLDER except those under an `include/` or `fragments/`
# folder (pieces other scenes include) and notebook checkpoints. Each is rendered at 64×48,
# 2 samples per pixel, one pass, 20 000 photons, at most 120 s:
#   renders  exit 0 and an image (caustic refuses to write non-finite pixels)
#   refused  exit 2: an error naming the file, line and element (is the reason right? see the
#            report's last column)
#   fails    anything else: a panic (101), a timeout (124), a crash
# The report has a line per scene: status, exit code, scene, the first `error:` line.
set -u
caustic="${CAUSTIC:-target/release/caustic}"
report=""
while getopts "b:o:" opt; do
    case "$opt" in
        b) caustic="$OPTARG" ;;
        o) report="$OPTARG" ;;
        *) echo "usage: $0 [-b CAUSTIC] [-o REPORT.tsv] FOLDER..." >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
if [ $# -eq 0 ]; then
    echo "usage: $0 [-b CAUSTIC] [-o REPORT.tsv] FOLDER..." >&2
    exit 2
fi
if [ ! -x "$caustic" ]; then
    echo "no caustic binary at $caustic (cargo build --release, or -b PATH)" >&2
    exit 2
fi
caustic="$(cd "$(dirname "$caustic")" && pwd)/$(basename "$caustic")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="${report:-$tmp/report.tsv}"
: > "$out"

renders=0 refused=0 fails=0
while IFS= read -r -d '' scene; do
    dir="$(dirname "$scene")"
    name="$(basename "$scene")"
    # Run from the scene's folder, as Mitsuba's own test and documentation scripts do.
    (cd "$dir" && timeout 120 "$caustic" render "$name" -o "$tmp/image.exr" --width 64 --height 48 \
        --spp 2 --passes 1 --photons 20000 --threads 1) > "$tmp/stdout" 2> "$tmp/stderr"
    code=$?
    message="$(grep -m1 '^error' "$tmp/stderr" | tr '\t' ' ')"
    if [ "$code" -eq 0 ] && [ -s "$tmp/image.exr" ]; then
        status=renders; renders=$((renders + 1))
    elif [ "$code" -eq 2 ]; then
        status=refused; refused=$((refused + 1))
    else
        status=fails; fails=$((fails + 1))
        [ -n "$message" ] || message="$(tail -n 1 "$tmp/stderr" | tr '\t' ' ')"
    fi
    rm -f "$tmp/image.exr"
    printf '%s\t%s\t%s\t%s\n' "$status" "$code" "$scene" "$message" >> "$out"
done < <(find "$@" -name '*.xml' -not -path '*/include/*' -not -path '*/fragments/*' \
    -not -path '*/.ipynb_checkpoints/*' -print0 | sort -z)

cat "$out"
echo "renders: $renders, refused: $refused, fails: $fails"
