#!/usr/bin/env python3
"""How each phase of a caustic render grows with the photon count and the image size.

    python3 bench/scaling.py [--scene seed-spheres] [--runs 3] [--threads 2] [--huge] [--json FILE]

Renders the scene with `caustic render --json` in a fresh process per run (so that each run's
peak resident memory is its own, read with wait4), for

  * photons emitted 10^5, 10^6, 10^7 (and, with --huge, 10^8 and enough to store 10^8) at the
    scene's image size, 1 spp;
  * images 320x240, 640x480, 1280x720, 1920x1080 at 10^6 photons, 1 spp;

and prints the median of each phase over --runs runs, with growth factors: the tree build is
compared with n log n, the camera pass with the pixel count. Only the standard library is
used; the binary is built first (cargo build --release).
"""
import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "caustic"


def run_once(args, out):
    """One render in its own process: (stats dict, peak resident bytes)."""
    cmd = [str(BINARY), "render", *args, "-o", out, "--json"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    stdout = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"scaling: {' '.join(cmd)} failed with exit code {proc.returncode}")
    stats = json.loads(stdout)["stats"]
    return stats, usage.ru_maxrss * 1024  # ru_maxrss is in KiB on Linux


def measure(scene, extra, runs, threads, out):
    results = [run_once([scene, "--threads", str(threads), "--spp", "1", *extra], out) for _ in range(runs)]
    stats = results[0][0]
    med = lambda key: statistics.median(r[0]["times"][key] for r in results)
    return {
        "photons_emitted": stats["photons_emitted"],
        "photons_stored": stats["photons_stored"],
        "width": stats["width"],
        "height": stats["height"],
        "photon_tracing_ms": med("photon_tracing_ms"),
        "tree_build_ms": med("tree_build_ms"),
        "camera_pass_ms": med("camera_pass_ms"),
        "total_ms": med("total_ms"),
        "peak_memory_bytes": max(r[1] for r in results),
        "bytes_per_photon": stats.get("bytes_per_photon"),
        "runs": runs,
    }


def photon_table(rows):
    lines = [
        "| photons emitted | stored | photon tracing ms | × | tree build ms | × | × n log n predicts | camera pass ms | total ms | peak memory |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    prev = None
    for r in rows:
        n = max(r["photons_stored"], 2)
        if prev:
            pn = max(prev["photons_stored"], 2)
            trace_x = f"{r['photon_tracing_ms'] / prev['photon_tracing_ms']:.1f}"
            build_x = f"{r['tree_build_ms'] / prev['tree_build_ms']:.1f}"
            predicted = f"{(n * math.log2(n)) / (pn * math.log2(pn)):.1f}"
        else:
            trace_x = build_x = predicted = "–"
        lines.append(
            f"| {r['photons_emitted']:.0e} | {r['photons_stored']:,} | {r['photon_tracing_ms']:.0f} | {trace_x} | "
            f"{r['tree_build_ms']:.0f} | {build_x} | {predicted} | {r['camera_pass_ms']:.0f} | {r['total_ms']:.0f} | "
            f"{r['peak_memory_bytes'] / 2**20:,.0f} MiB |"
        )
        prev = r
    return "\n".join(lines)


def size_table(rows):
    lines = [
        "| image | pixels | camera pass ms | × | × pixels | ns per pixel | total ms | peak memory |",
        "|---|---|---|---|---|---|---|---|",
    ]
    prev = None
    for r in rows:
        pixels = r["width"] * r["height"]
        if prev:
            pp = prev["width"] * prev["height"]
            cam_x = f"{r['camera_pass_ms'] / prev['camera_pass_ms']:.2f}"
            pix_x = f"{pixels / pp:.2f}"
        else:
            cam_x = pix_x = "–"
        lines.append(
            f"| {r['width']}×{r['height']} | {pixels:,} | {r['camera_pass_ms']:.0f} | {cam_x} | {pix_x} | "
            f"{r['camera_pass_ms'] * 1e6 / pixels:.0f} | {r['total_ms']:.0f} | {r['peak_memory_bytes'] / 2**20:,.0f} MiB |"
        )
        prev = r
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default="seed-spheres")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--huge", action="store_true", help="add 10^8 photons emitted and 10^8 stored (minutes, ~10 GiB)")
    parser.add_argument("--huge-emitted", type=float, default=6.8e8, help="photons emitted to store about 10^8 (seed-spheres stores ~14.8 %%)")
    parser.add_argument("--json", help="also write the measurements here")
    args = parser.parse_args()

    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    out = os.path.join(tempfile.mkdtemp(prefix="caustic-scaling-"), "image.exr")

    counts = [1e5, 1e6, 1e7] + ([1e8, args.huge_emitted] if args.huge else [])
    photons = []
    for n in counts:
        runs = args.runs if n <= 1e7 else 1
        print(f"scaling: {n:.0e} photons ({runs} run(s))", file=sys.stderr)
        photons.append(measure(args.scene, ["--photons", str(int(n))], runs, args.threads, out))
    sizes = []
    for w, h in [(320, 240), (640, 480), (1280, 720), (1920, 1080)]:
        print(f"scaling: {w}x{h}", file=sys.stderr)
        sizes.append(measure(args.scene, ["--photons", "1000000", "--width", str(w), "--height", str(h)], args.runs, args.threads, out))

    print(f"Scene {args.scene}, {args.threads} threads, 1 spp, medians of {args.runs} runs (1 run above 10^7 photons).\n")
    print("Photons (at the scene's image size):\n")
    print(photon_table(photons))
    print("\nImage size (10^6 photons emitted):\n")
    print(size_table(sizes))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"photons": photons, "sizes": sizes}, indent=2))


if __name__ == "__main__":
    main()
