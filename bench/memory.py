#!/usr/bin/env python3
"""The memory estimate against measured peaks (docs/reliability.md).

Renders each case once in its own process (`caustic render ... --json`, which prints the
estimate it checked before the first photon) and reads the process's peak resident memory
with wait4, as bench/scaling.py does. Prints a table: estimate, measured peak, error, and for
the photon-heavy cases the peak's bytes per stored photon above a photon-free run of the same
scene (the photon pass and map build against the finished map's 20 bytes).

    python3 bench/memory.py [--binary target/release/caustic] [--json out.json]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CASES = [
    # (label, scene, extra arguments)
    ("seed-spheres 10^7 photons", "seed-spheres", ["--photons", "10000000"]),
    ("seed-spheres 10^8 photons", "seed-spheres", ["--photons", "100000000"]),
    ("seed-all 3·10^7 photons", "seed-all", ["--photons", "30000000"]),
    ("seed-spheres-pbr photon-mapping, 10^7 + 4·10^6 global", "seed-spheres-pbr",
     ["--integrator", "photon-mapping", "--photons", "10000000", "--global-photons", "4000000",
      "--spp", "1"]),
    ("seed-cone 1920×1080, 10^6 photons", "seed-cone",
     ["--width", "1920", "--height", "1080", "--photons", "1000000"]),
    # The progressive integrator (Mitsuba scenes' own): a pass's photons, grid and samples on
    # top of the accumulator of all the passes.
    ("cornell_caustic.xml progressive, 4·10^6 photons a pass", "tests/reference/cornell_caustic.xml",
     ["--photons-per-pass", "4000000", "--passes", "2"]),
    ("seed-spheres-pbr progressive 1920×1080, 2·10^6 photons a pass", "seed-spheres-pbr",
     ["--integrator", "progressive", "--width", "1920", "--height", "1080",
      "--photons-per-pass", "2000000", "--passes", "2"]),
    ("the same with --layers all", "seed-spheres-pbr",
     ["--integrator", "progressive", "--width", "1920", "--height", "1080",
      "--photons-per-pass", "2000000", "--passes", "2", "--layers", "all"]),
]


def measure(binary, scene, extra, out):
    cmd = [binary, "render", scene, "-o", out, "--json", "--threads", "2"] + extra
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    stdout = proc.stdout.read()
    stderr = proc.stderr.read()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(cmd)} failed: {stderr.decode()}")
    report = json.loads(stdout)
    return report, usage.ru_maxrss * 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default="target/release/caustic")
    parser.add_argument("--json")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, scene, extra in CASES:
            # Layers need an EXR; otherwise the cheapest file to write.
            out = os.path.join(tmp, "out.exr" if "--layers" in extra else "out.pfm")
            report, peak = measure(args.binary, scene, extra, out)
            estimate = report["memory"]["estimate"]
            stats = report["stats"]
            stored = stats["photons_stored"] + stats["global_photons_stored"]
            if "--passes" in extra:
                # Progressive: the photons of one pass are what a pass holds.
                stored //= int(extra[extra.index("--passes") + 1])
            # The same scene without photons: what the photons add to the peak.
            no_photons = [a for a in extra]
            for flag in ("--photons", "--global-photons", "--photons-per-pass"):
                if flag in no_photons:
                    i = no_photons.index(flag)
                    no_photons[i + 1] = "0"
            _, base_peak = measure(args.binary, scene, no_photons, out)
            row = {
                "case": label,
                "estimate_bytes": estimate["peak_bytes"],
                "measured_bytes": peak,
                "error": estimate["peak_bytes"] / peak - 1,
                "photons_stored": stored,
                "estimated_stored": estimate["caustic_photons_stored"] + estimate["global_photons_stored"],
                "bytes_per_stored_photon_at_peak": (peak - base_peak) / stored if stored else None,
            }
            rows.append(row)
            print(f"{label}: estimate {row['estimate_bytes'] / 2**20:.0f} MiB, measured "
                  f"{peak / 2**20:.0f} MiB ({100 * row['error']:+.1f} %), {stored} stored "
                  f"(estimated {row['estimated_stored']}), "
                  + (f"{row['bytes_per_stored_photon_at_peak']:.1f} bytes a stored photon at the peak"
                     if stored else ""), flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
