#!/usr/bin/env python3
"""Peer comparison: time for caustic and for Mitsuba 3's `ptracer` to reach a given error.

Run through bench/peer/run.sh, which sets up Mitsuba in a virtual environment and builds caustic.

1. A converged reference: Mitsuba ptracer in passes with distinct seeds for a time budget,
   cached outside the repository; its own noise is estimated from two independent halves.
2. A ladder of budgets per renderer: Mitsuba at increasing spp (one render call each), caustic
   at increasing spp for each pair of (caustic photons, global photons). Each point is rendered
   once for its error and timed --repeats times (median).
3. Error over the pixels ptracer can see, by `caustic compare --scene`: energy-weighted relative
   RMSE, measured and corrected for the reference's own noise; per-pixel figures beside it.
4. For each target error, the time each renderer needs and the ratio. See README.md.
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import pathlib
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import types

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
TARGETS = (0.10, 0.05, 0.02)
# (metric, clock) of each time-to-target table; the first is the primary one.
TABLES = {
    ("energy_rel_rmse_corrected", "seconds"): "noise-corrected energy-weighted relative RMSE, wall clock (primary)",
    ("energy_rel_rmse", "seconds"): "measured energy-weighted relative RMSE, wall clock",
    ("energy_rel_rmse_corrected", "cpu_seconds"):
        "noise-corrected energy-weighted relative RMSE, CPU time (user + system, all threads; "
        "less sensitive to other load on the machine)",
}
# Ladder seeds are far from the reference's (pass k uses seed k), so no image shares samples.
MITSUBA_LADDER_SEED = 1_000_000
WARMUP_SEED = 999_999

FULL = {
    "reference_seconds": 1200.0,
    "mitsuba_spp": "16,32,64,128,256,512,1024,2048,4096",
    "caustic_spp": "1,2,4,8,16,32,64,128,256,512",
    "caustic_maps": "250000:100000,1000000:250000,4000000:1000000,16000000:1000000",
    "max_point_seconds": 90.0,
}
QUICK = {
    "reference_seconds": 30.0,
    "mitsuba_spp": "16,32,64",
    "caustic_spp": "1,2,4",
    "caustic_maps": "250000:100000,1000000:250000",
    "max_point_seconds": 15.0,
}


def log(*a):
    print("peer:", *a, file=sys.stderr, flush=True)


def ints(text):
    return [int(float(x)) for x in text.split(",") if x.strip()]


def maps(text):
    out = []
    for item in text.split(","):
        if item.strip():
            p, g = item.split(":")
            out.append((int(float(p)), int(float(g))))
    return out


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="bench/peer/run.sh", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", type=pathlib.Path, default=REPO / "tests/reference/seed_spheres_pbr.xml",
                    help="Mitsuba XML scene both renderers read (default: the physically based seed scene)")
    ap.add_argument("--caustic", type=pathlib.Path, default=REPO / "target/release/caustic",
                    help="caustic binary (run.sh builds target/release/caustic)")
    ap.add_argument("--variant", default=os.environ.get("CAUSTIC_MITSUBA_VARIANT", "llvm_ad_rgb"))
    ap.add_argument("--quick", action="store_true",
                    help="tiny reference budget and short ladders: checks the pipeline in a few minutes")
    ap.add_argument("--reference-seconds", type=float,
                    help=f"reference time budget (default {FULL['reference_seconds']:.0f}; "
                         f"--quick {QUICK['reference_seconds']:.0f}); a cached reference with at "
                         "least this budget is reused")
    ap.add_argument("--reference-pass-spp", type=int, default=64, help="spp per reference pass (default 64)")
    ap.add_argument("--force-reference", action="store_true", help="render the reference even if one is cached")
    ap.add_argument("--cache-dir", type=pathlib.Path,
                    default=pathlib.Path(os.environ.get("CAUSTIC_PEER_CACHE",
                                                        pathlib.Path.home() / ".cache/caustic-peer")),
                    help="where references are kept (default $CAUSTIC_PEER_CACHE or ~/.cache/caustic-peer)")
    ap.add_argument("--mitsuba-spp", help=f"Mitsuba ladder, spp (default {FULL['mitsuba_spp']})")
    ap.add_argument("--caustic-spp", help=f"caustic ladder, spp (default {FULL['caustic_spp']})")
    ap.add_argument("--caustic-maps",
                    help="caustic ladder, comma-separated CAUSTIC_PHOTONS:GLOBAL_PHOTONS pairs, each run over "
                         f"every --caustic-spp (default {FULL['caustic_maps']})")
    ap.add_argument("--max-point-seconds", type=float,
                    help="end a ladder (or a caustic photon pair's spp series) before a point predicted to take "
                         f"longer than this (default {FULL['max_point_seconds']:.0f})")
    ap.add_argument("--floor-ratio", type=float, default=0.9,
                    help="end a caustic photon pair's spp series once quadrupling spp (its last two doublings) "
                         "lowered its corrected error by less than this factor (pure noise: 0.5; near 1: a floor, "
                         "the density estimate's bias; default 0.9; 0 never ends early)")
    ap.add_argument("--repeats", type=int, default=3, help="timings per ladder point, median taken (default 3)")
    ap.add_argument("--keep-images", type=pathlib.Path, help="keep every ladder image in this directory")
    ap.add_argument("--json", type=pathlib.Path, dest="json_out", help="also write all results to this JSON file")
    ap.add_argument("--from-json", type=pathlib.Path,
                    help="render nothing: recompute the times to target and print the tables of a saved --json run")
    args = ap.parse_args(argv)
    preset = QUICK if args.quick else FULL
    for k, v in preset.items():
        if getattr(args, k) is None:
            setattr(args, k, v)
    args.mitsuba_spp = ints(args.mitsuba_spp)
    args.caustic_spp = ints(args.caustic_spp)
    args.caustic_maps = maps(args.caustic_maps)
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    args.scene = args.scene.resolve()
    return args


# ---------------------------------------------------------------------------------------------
# caustic compare: the metric


def compare(caustic, image, reference, scene):
    """`caustic compare IMAGE REF --scene XML --json`: pixels that see glass or mirrors left out."""
    out = subprocess.run([str(caustic), "compare", str(image), str(reference), "--scene", str(scene), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def corrected(e, sigma):
    """Error against the true image: the reference's own noise removed in quadrature."""
    return math.sqrt(max(0.0, e * e - sigma * sigma))


def metrics(c, sigma):
    return {
        "energy_rel_rmse": c["energy_rel_rmse"],
        "energy_rel_rmse_corrected": corrected(c["energy_rel_rmse"], sigma),
        "rel_rmse": c["rel_rmse"],
        "rel_rmse_robust": c["rel_rmse_robust"],
        "block_rel_rmse": c["block_rel_rmse"],
        "mean_ratio": c["mean_ratio"],
        "pixels": c["pixels"],
    }


# ---------------------------------------------------------------------------------------------
# The reference


def cache_key(scene, mi, dr, variant):
    h = hashlib.sha256(scene.read_bytes())
    h.update(f"\0mitsuba {mi.__version__}\0drjit {dr.__version__}\0{variant}".encode())
    return h.hexdigest()[:16]


def cached_reference(folder, budget):
    """The cached reference with the largest budget of at least `budget`, or None."""
    best = None
    for js in folder.glob("ref-*s.json"):
        try:
            meta = json.loads(js.read_text())
        except (OSError, ValueError):
            continue
        files = [folder / meta["files"][k] for k in ("full", "half_a", "half_b")]
        if meta["budget_seconds"] >= budget and all(f.exists() for f in files):
            if best is None or meta["budget_seconds"] > best["budget_seconds"]:
                best = meta
    return best


def render_reference(mi, dr, args, folder, variant):
    sys.path.insert(0, str(REPO / "tests/reference"))
    import render_references as rr  # the passes/halves logic of the committed references
    import numpy as np

    log(f"rendering the reference: ptracer, {args.reference_seconds:.0f} s in passes of "
        f"{args.reference_pass_spp} spp (cache {folder})")
    ns = types.SimpleNamespace(pass_spp=args.reference_pass_spp, max_depth=None, spp=None,
                               budget=args.reference_seconds)
    full, half_a, half_b, info = rr.render_scene(mi, args.scene, ns)
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"ref-{args.reference_seconds:g}s"
    files = {"full": f"{stem}.exr", "half_a": f"{stem}-a.exr", "half_b": f"{stem}-b.exr"}
    for key, img in (("full", full), ("half_a", half_a), ("half_b", half_b)):
        tmp = folder / (files[key] + ".tmp.exr")
        mi.Bitmap(img.astype(np.float32), mi.Bitmap.PixelFormat.RGB).write(str(tmp))
        os.replace(tmp, folder / files[key])
    meta = {
        "scene": str(args.scene.relative_to(REPO)) if args.scene.is_relative_to(REPO) else str(args.scene),
        "mitsuba_version": mi.__version__, "drjit_version": dr.__version__, "variant": variant,
        "libllvm": os.environ.get("DRJIT_LIBLLVM_PATH") if variant.startswith("llvm") else None,
        "integrator": "ptracer", "budget_seconds": args.reference_seconds,
        "seeds": f"pass k uses seed k, k = 0..{info['passes'] - 1}; half A = even k, half B = odd k",
        **info,
        "noise_unmasked": rr.noise_stats(half_a, half_b, 0.01),
        "files": files,
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    tmp = folder / f"{stem}.tmp.json"
    tmp.write_text(json.dumps(meta, indent=2) + "\n")
    os.replace(tmp, folder / f"{stem}.json")  # last: a JSON means the EXRs are complete
    return meta


def reference(mi, dr, args, variant):
    folder = args.cache_dir / cache_key(args.scene, mi, dr, variant)
    meta = None if args.force_reference else cached_reference(folder, args.reference_seconds)
    if meta is None:
        meta = render_reference(mi, dr, args, folder, variant)
    else:
        log(f"using the cached reference {folder / meta['files']['full']} "
            f"({meta['spp']} spp, {meta['seconds']} s)")
    paths = {k: folder / v for k, v in meta["files"].items()}
    # Its own noise over the compared pixels, from the halves: the full image averages them, so
    # sigma_full ~= error(A, B) / 2 (averaging halves: 1/sqrt 2; A - B: sqrt 2 x one half).
    halves = compare(args.caustic, paths["half_a"], paths["half_b"], args.scene)
    sigma = {
        "energy_rel_rmse": halves["energy_rel_rmse"] / 2,
        "rel_rmse": halves["rel_rmse"] / 2,
        "rel_rmse_robust": halves["rel_rmse_robust"] / 2,
        "block_rel_rmse": halves["block_rel_rmse"] / 2,
        "halves_mean_ratio": halves["mean_ratio"],
    }
    return {**meta, "path": str(paths["full"]), "noise": sigma}


# ---------------------------------------------------------------------------------------------
# Ladders


def predict(done, x):
    """Seconds for ladder value x from the points done so far: a line through the last two."""
    if not done:
        return 0.0
    if len(done) == 1:
        (x1, t1), = done
        return t1 * x / x1
    (x1, t1), (x2, t2) = done[-2:]
    slope = (t2 - t1) / (x2 - x1)
    return t2 + slope * (x - x2) if slope > 0 else t2 * x / x2


def mitsuba_ladder(mi, dr, args, ref, work, sigma):
    import numpy as np

    scene = mi.load_file(str(args.scene))

    def render(spp, seed):
        t0, c0 = time.perf_counter(), time.process_time()  # process CPU time: every thread
        img = mi.render(scene, seed=seed, spp=spp)  # the render and the film's develop
        dr.eval(img)
        dr.sync_thread()
        return img, time.perf_counter() - t0, time.process_time() - c0

    # Warm-up: the first call JIT-compiles the kernels; no timed call includes that.
    _, warmup, _ = render(args.mitsuba_spp[0], WARMUP_SEED)
    log(f"mitsuba warm-up render ({args.mitsuba_spp[0]} spp, JIT compile): {warmup:.2f} s")
    points, done, stopped = [], [], None
    for i, spp in enumerate(args.mitsuba_spp):
        guess = predict(done, spp)
        if guess > args.max_point_seconds:
            stopped = f"{spp} spp predicted {guess:.0f} s > --max-point-seconds {args.max_point_seconds:g}"
            break
        seed = MITSUBA_LADDER_SEED + i
        times, cpus = [], []
        exr = work / f"mitsuba-{spp}spp.exr"
        for r in range(args.repeats):
            img, t, cpu = render(spp, seed)
            times.append(t)
            cpus.append(cpu)
            if r == 0:
                arr = np.array(img, dtype=np.float32)[..., :3]
                mi.Bitmap(np.ascontiguousarray(arr), mi.Bitmap.PixelFormat.RGB).write(str(exr))
            del img
        sec = statistics.median(times)
        done.append((spp, sec))
        p = {"spp": spp, "seed": seed, "seconds": sec, "times": times,
             "cpu_seconds": statistics.median(cpus), "cpu_times": cpus,
             **metrics(compare(args.caustic, exr, ref, args.scene), sigma)}
        points.append(p)
        log(f"mitsuba {spp:5d} spp: {sec:7.2f} s  energy rel. RMSE {100 * p['energy_rel_rmse']:.2f} % "
            f"(corrected {100 * p['energy_rel_rmse_corrected']:.2f} %)")
    return {"warmup_seconds": warmup, "points": points, "stopped": stopped}


def children_cpu():
    """User + system CPU seconds of the finished child processes."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def caustic_ladder(args, ref, work, sigma):
    # Warm-up: page in the binary, so the first timed process does not pay for it.
    subprocess.run([str(args.caustic), "render", str(args.scene), "-o", str(work / "warmup.exr"),
                    "--spp", "1", "--photons", "1000", "--global-photons", "1000", "--json"],
                   check=True, capture_output=True)
    points, stopped = [], []
    seed = 0
    for photons, global_photons in args.caustic_maps:
        done = []
        for spp in args.caustic_spp:
            guess = predict(done, spp)
            if guess > args.max_point_seconds:
                stopped.append(f"{photons}:{global_photons} at {spp} spp: predicted {guess:.0f} s "
                               f"> --max-point-seconds {args.max_point_seconds:g}")
                break
            seed += 1
            exr = work / f"caustic-{spp}spp-{photons}-{global_photons}.exr"
            walls, cpus, totals, stats = [], [], [], None
            for r in range(args.repeats):
                out = exr if r == 0 else work / "caustic-repeat.exr"
                cmd = [str(args.caustic), "render", str(args.scene), "-o", str(out), "--spp", str(spp),
                       "--photons", str(photons), "--global-photons", str(global_photons),
                       "--seed", str(seed), "--json"]
                t0, c0 = time.perf_counter(), children_cpu()
                res = subprocess.run(cmd, check=True, capture_output=True, text=True)
                walls.append(time.perf_counter() - t0)
                cpus.append(children_cpu() - c0)
                stats = json.loads(res.stdout)["stats"]
                totals.append(stats["times"]["total_ms"] / 1000)
            sec = statistics.median(walls)
            p = {"spp": spp, "photons": photons, "global_photons": global_photons, "seed": seed,
                 "seconds": sec, "times": walls, "render_total_seconds": statistics.median(totals),
                 "cpu_seconds": statistics.median(cpus), "cpu_times": cpus,
                 "photons_stored": stats.get("photons_stored"),
                 "global_photons_stored": stats.get("global_photons_stored"),
                 **metrics(compare(args.caustic, exr, ref, args.scene), sigma)}
            points.append(p)
            done.append((spp, sec))
            col = [q for q in points if (q["photons"], q["global_photons"]) == (photons, global_photons)]
            floor = args.floor_ratio > 0 and len(col) >= 3 and col[-1]["spp"] == 4 * col[-3]["spp"] and \
                col[-1]["energy_rel_rmse_corrected"] > args.floor_ratio * col[-3]["energy_rel_rmse_corrected"]
            log(f"caustic {spp:4d} spp {photons:>9d} : {global_photons:>8d} photons: {sec:7.2f} s  "
                f"energy rel. RMSE {100 * p['energy_rel_rmse']:.2f} % "
                f"(corrected {100 * p['energy_rel_rmse_corrected']:.2f} %)")
            if floor:
                stopped.append(f"{photons}:{global_photons} after {spp} spp: a floor, 4× the spp lowered the "
                               f"corrected error only {col[-1]['energy_rel_rmse_corrected'] / col[-3]['energy_rel_rmse_corrected']:.2f}×"
                               f" (--floor-ratio {args.floor_ratio:g})")
                break
    return {"points": points, "stopped": stopped}


# ---------------------------------------------------------------------------------------------
# Time to a target


def series_of(p):
    """The ladder a point belongs to: caustic's photon pair (spp varies along it), or Mitsuba's."""
    return (p.get("photons"), p.get("global_photons"))


def time_to_target(points, key, target, clock="seconds"):
    """Seconds to reach `target` on metric `key`, on `clock` ("seconds": wall, or "cpu_seconds").

    Per series (Mitsuba's ladder; each caustic photon pair's spp series): the series' Pareto
    front (its points by time, each with a lower error than every faster one), and log-log
    interpolation between the last front point above the target and the first at or below it
    (if the fastest point already reaches it, its time: an upper bound). The result is the
    fastest series; "first_*" is the fastest single point that reaches the target. Interpolating
    only along a series never joins a setting stuck on a floor above the target to another."""
    pts = [p for p in points if p.get(clock) is not None]
    if not pts:
        return {"reached": False}
    reached = []
    for s in sorted({series_of(p) for p in pts}, key=str):
        r = series_time(sorted((p for p in pts if series_of(p) == s), key=lambda p: p[clock]), key, target, clock)
        if r is not None:
            reached.append(r)
    if not reached:
        b = min(pts, key=lambda p: p[key])
        return {"reached": False, "best_error": b[key], "best_seconds": b[clock], "best_point": describe(b),
                "largest_seconds": max(p[clock] for p in pts)}
    best = min(reached, key=lambda r: r["seconds"])
    first = min((p for p in pts if p[key] <= target), key=lambda p: p[clock])
    return {**best, "reached": True, "first_seconds": first[clock], "first_point": describe(first),
            "first_error": first[key]}


def series_time(pts, key, target, clock):
    front, best = [], math.inf
    for p in pts:
        if p[key] < best:
            front.append(p)
            best = p[key]
    hit = next((i for i, p in enumerate(front) if p[key] <= target), None)
    if hit is None:
        return None
    b = front[hit]
    if hit == 0:
        return {"seconds": b[clock], "upper_bound": True, "between": None}
    a = front[hit - 1]
    ea, eb = a[key], max(b[key], 1e-9)
    f = (math.log(target) - math.log(ea)) / (math.log(eb) - math.log(ea))
    t = math.exp(math.log(a[clock]) + f * (math.log(b[clock]) - math.log(a[clock])))
    return {"seconds": t, "upper_bound": False, "between": [describe(a), describe(b)]}


def describe(p):
    if "photons" in p:
        return f"{p['spp']} spp, {p['photons']:.3g}:{p['global_photons']:.3g} photons"
    return f"{p['spp']} spp"


def ratio(m, c):
    """Mitsuba time / caustic time, with bounds where one side did not reach the target."""
    if m["reached"] and c["reached"]:
        bound = {(False, False): None, (False, True): "lower", (True, False): "upper",
                 (True, True): "unknown"}[(m["upper_bound"], c["upper_bound"])]
        return {"value": m["seconds"] / c["seconds"], "bound": bound}
    if c["reached"] and "largest_seconds" in m:  # Mitsuba needs more than its slowest point
        return {"value": m["largest_seconds"] / c["seconds"], "bound": "lower"}
    if m["reached"] and "largest_seconds" in c:
        return {"value": m["seconds"] / c["largest_seconds"], "bound": "upper"}
    return {"value": None, "bound": None}


# ---------------------------------------------------------------------------------------------
# Report


def pct(x):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.2f} %"


def secs(x):
    return "—" if x is None else f"{x:.2f}"


def fmt_time(r):
    if not r.get("reached"):
        if "best_error" not in r:
            return "not measured"
        return f"not reached (best {pct(r['best_error'])} at {r['best_seconds']:.1f} s)"
    s = f"{'≤ ' if r['upper_bound'] else ''}{r['seconds']:.2f} s"
    if r.get("between"):
        s += f" ({r['between'][0]} → {r['between'][1].split(', ')[0]})"
    return s + f"; first point {r['first_seconds']:.2f} s ({r['first_point']})"


def fmt_ratio(q):
    if q["value"] is None:
        return "—"
    return {"lower": "> ", "upper": "< ", "unknown": "~ ", None: ""}[q["bound"]] + f"{q['value']:.2f}×"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def report(res):
    ref, m, c = res["reference"], res["mitsuba"], res["caustic"]
    out = []
    out.append(f"# Peer comparison: {res['scene']}, {res['width']}×{res['height']}\n")
    out.append(f"Machine: {res['machine']['cpus']} CPUs ({res['machine']['cpu']}), load average "
               f"{res['machine']['loadavg_start']} at the start, {res['machine']['loadavg_end']} at the end. "
               f"caustic {res['caustic']['git']}; Mitsuba {ref['mitsuba_version']} {ref['variant']}.\n")
    n = ref["noise"]
    out.append(f"Reference: Mitsuba ptracer, {ref['spp']} spp ({ref['passes']} passes of {ref['pass_spp']}) in "
               f"{ref['seconds']} s (budget {ref['budget_seconds']:g} s); own noise from its halves, over the "
               f"compared pixels: energy-weighted {pct(n['energy_rel_rmse'])}, per pixel {pct(n['rel_rmse'])} "
               f"(robust {pct(n['rel_rmse_robust'])}), 4×4 blocks {pct(n['block_rel_rmse'])}. "
               f"Corrected error = sqrt(max(0, e² − {pct(n['energy_rel_rmse'])}²)).\n")
    out.append(f"## Mitsuba ptracer ladder ({ref['variant']}; warm-up {m['warmup_seconds']:.2f} s not counted; "
               f"median of {res['repeats']} timings; CPU s: the process's CPU time over the render call)\n")
    out.append(table(["spp", "seconds", "CPU s", "energy rel. RMSE", "corrected", "per pixel", "robust",
                      "mean ratio"],
                     [[p["spp"], f"{p['seconds']:.2f}", secs(p.get('cpu_seconds')), pct(p["energy_rel_rmse"]),
                       pct(p["energy_rel_rmse_corrected"]), pct(p["rel_rmse"]), pct(p["rel_rmse_robust"]),
                       f"{p['mean_ratio']:.4f}"] for p in m["points"]]))
    if m["stopped"]:
        out.append(f"\nstopped: {m['stopped']}")
    out.append(f"\n## caustic ladder (wall clock of the process, median of {res['repeats']}; "
               "render total from its --json and the process's CPU time beside)\n")
    out.append(table(["spp", "caustic photons", "global photons", "seconds", "render total s", "CPU s",
                      "energy rel. RMSE", "corrected", "per pixel", "robust", "mean ratio"],
                     [[p["spp"], f"{p['photons']:.3g}", f"{p['global_photons']:.3g}", f"{p['seconds']:.2f}",
                       f"{p['render_total_seconds']:.2f}", secs(p.get('cpu_seconds')), pct(p["energy_rel_rmse"]),
                       pct(p["energy_rel_rmse_corrected"]), pct(p["rel_rmse"]), pct(p["rel_rmse_robust"]),
                       f"{p['mean_ratio']:.4f}"] for p in c["points"]]))
    for s in c["stopped"]:
        out.append(f"\nstopped: {s}")
    # How the error falls as spp doubles, per photon pair: 0.71 is pure noise; near 1, a floor.
    out.append("\nCorrected error × per doubling of spp (pure noise: 0.71; near 1: a floor, e.g. "
               "density-estimation bias):\n")
    for pair in res["caustic_maps"]:
        col = [p for p in c["points"] if (p["photons"], p["global_photons"]) == tuple(pair)]
        steps = [f"{b['energy_rel_rmse_corrected'] / a['energy_rel_rmse_corrected']:.2f}"
                 if a["energy_rel_rmse_corrected"] > 0 else "—" for a, b in zip(col, col[1:])]
        out.append(f"- {pair[0]:.3g}:{pair[1]:.3g} photons, spp {col[0]['spp'] if col else '-'}→"
                   f"{col[-1]['spp'] if col else '-'}: {' '.join(steps) or '—'}")
    for tab in res["targets"]:
        out.append(f"\n## Time to target: {TABLES[(tab['metric'], tab['clock'])]}\n")
        rows = []
        for t in tab["rows"]:
            rows.append([pct(t["target"]), fmt_time(t["mitsuba"]), fmt_time(t["caustic"]), fmt_ratio(t["ratio"])])
        out.append(table(["target", "Mitsuba ptracer", "caustic", "Mitsuba / caustic"], rows))
    out.append("\nTimes are log-log interpolated between the two points named, along one series (Mitsuba's "
               "ladder, or one caustic photon pair's spp series; the fastest series is taken); ≤: the "
               "series' fastest point already reaches the target. The fastest single ladder point that "
               "reaches it is given beside. Ratios with > or < are bounds (one side not reached, or "
               "only an upper bound); ~: both are upper bounds.")
    return "\n".join(out)


def machine():
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpus": os.cpu_count(), "cpu": cpu, "machine": platform.machine(),
            "python": platform.python_version(), "loadavg_start": " ".join(f"{x:.2f}" for x in os.getloadavg())}


def git_describe():
    try:
        rev = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], check=True,
                             capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                               check=True, capture_output=True, text=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def targets(res):
    """The time-to-target tables of a run; a CPU-time table only where every point has CPU times."""
    out = []
    for key, clock in TABLES:
        if any(p.get(clock) is None for p in res["mitsuba"]["points"] + res["caustic"]["points"]):
            continue
        rows = []
        for target in TARGETS:
            tm = time_to_target(res["mitsuba"]["points"], key, target, clock)
            tc = time_to_target(res["caustic"]["points"], key, target, clock)
            rows.append({"target": target, "mitsuba": tm, "caustic": tc, "ratio": ratio(tm, tc)})
        out.append({"metric": key, "clock": clock, "rows": rows})
    return out


def main(argv):
    args = parse_args(argv)
    if args.from_json:
        res = json.loads(args.from_json.read_text())
        res["targets"] = targets(res)
        print(report(res))
        if args.json_out:
            args.json_out.write_text(json.dumps(res, indent=2) + "\n")
        return 0
    try:
        import mitsuba as mi
        import drjit as dr
        import numpy  # noqa: F401  (render_references and the EXR writes need it)
    except ImportError as e:
        print(f"peer: skipped: Mitsuba 3 is not available in this Python ({e})", file=sys.stderr)
        return 0
    if not args.caustic.exists():
        print(f"peer: {args.caustic} not found (run bench/peer/run.sh, which builds it)", file=sys.stderr)
        return 2
    variant = args.variant
    try:
        mi.set_variant(variant)
    except Exception as e:  # no usable libLLVM: the (much slower) scalar variant
        log(f"variant {variant} unavailable ({e}); falling back to scalar_rgb")
        variant = "scalar_rgb"
        mi.set_variant(variant)
    if not variant.startswith("llvm"):
        log(f"warning: variant {variant}: Mitsuba's times are not representative of its llvm ptracer")

    started = time.time()
    res = {"scene": str(args.scene.relative_to(REPO)) if args.scene.is_relative_to(REPO) else str(args.scene),
           "command": "bench/peer/run.sh " + " ".join(argv), "machine": machine(), "repeats": args.repeats,
           "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
           "quick": args.quick, "caustic_maps": [list(x) for x in args.caustic_maps],
           "primary_metric": "energy_rel_rmse_corrected"}
    ref = reference(mi, dr, args, variant)
    res["reference"] = ref
    res["width"], res["height"] = ref["width"], ref["height"]
    sigma = ref["noise"]["energy_rel_rmse"]
    with tempfile.TemporaryDirectory(prefix="caustic-peer-") as tmp:
        work = args.keep_images or pathlib.Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        res["mitsuba"] = {"version": mi.__version__, "variant": variant,
                          **mitsuba_ladder(mi, dr, args, ref["path"], work, sigma)}
        res["caustic"] = {"binary": str(args.caustic), "git": git_describe(),
                          **caustic_ladder(args, ref["path"], work, sigma)}
    res["targets"] = targets(res)
    res["machine"]["loadavg_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    res["seconds"] = round(time.time() - started, 1)
    print(report(res))
    print(f"\n(whole run: {res['seconds']:.0f} s)")
    if args.json_out:
        args.json_out.write_text(json.dumps(res, indent=2) + "\n")
        log(f"wrote {args.json_out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
