#!/usr/bin/env python3
"""Render tests/reference/*.xml with Mitsuba 3's `ptracer` into <name>.exr + <name>.json.

Run through make_references.sh, which sets up the virtual environment and libLLVM.

Each scene is rendered in passes of --pass-spp samples per pixel with distinct seeds
(pass k uses seed k) until the per-scene time budget is used up; the number of passes
is even. The EXR is the mean of all passes. Passes with even seeds form half A, odd
seeds half B; the relative RMSE between the two halves estimates the reference's own
noise (see README.md). Only statistics of the halves are saved, never the half images.
"""
import argparse
import datetime
import json
import os
import pathlib
import platform
import sys
import time

import numpy as np


def luminance(img):
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]


def block_sum(l, k):
    h, w = (l.shape[0] // k) * k, (l.shape[1] // k) * k
    return l[:h, :w].reshape(h // k, k, w // k, k).sum(axis=(1, 3))


def noise_stats(half_a, half_b, rel_threshold, block=1):
    """Statistics of the difference between two independent half renders."""
    la, lb = luminance(half_a), luminance(half_b)
    if block > 1:
        la, lb = block_sum(la, block), block_sum(lb, block)
    m = 0.5 * (la + lb)
    positive = m[m > 0]
    # "small threshold": a fraction of a bright-but-robust level of the image
    ref_level = float(np.percentile(positive, 99.0)) if positive.size else 0.0
    thr = rel_threshold * ref_level
    mask = m > thr
    d = (la - lb)[mask] / m[mask]
    rel_rmse = float(np.sqrt(np.mean(d * d))) if d.size else float("nan")
    glob = float(np.sqrt(np.sum((la - lb)[mask] ** 2) / np.sum(m[mask] ** 2))) if d.size else float("nan")
    ad = np.abs(d)
    return {
        "block": f"{block}x{block} pixels summed" if block > 1 else "single pixels",
        "channel": "luminance (0.2126 R + 0.7152 G + 0.0722 B)",
        "threshold_fraction_of_p99": rel_threshold,
        "threshold": thr,
        "pixels_above_threshold": int(mask.sum()),
        "pixels_total": int(m.size),
        "pixels_zero_in_both_halves": int((m == 0).sum()),
        "halves_rel_rmse": rel_rmse,
        "halves_rel_abs_diff_p50": float(np.percentile(ad, 50)) if d.size else None,
        "halves_rel_abs_diff_p90": float(np.percentile(ad, 90)) if d.size else None,
        "halves_rel_abs_diff_p99": float(np.percentile(ad, 99)) if d.size else None,
        "halves_energy_weighted_rel_rmse": glob,
        "halves_mean_luminance_ratio_a_over_b": float(la.sum() / lb.sum()) if lb.sum() > 0 else None,
        # full image = mean of the two halves: sigma_full = sigma_half / sqrt(2),
        # and sigma(a - b) = sqrt(2) sigma_half, so sigma_full ~= rmse(a - b) / 2.
        "estimated_full_rel_noise": rel_rmse / 2.0,
        "estimated_full_energy_weighted_rel_noise": glob / 2.0,
        # robust to a few very noisy dim pixels: sigma ~= median|d| / 0.6745 for Gaussian d
        "estimated_full_rel_noise_robust": (float(np.percentile(ad, 50)) / 0.6745 / 2.0) if d.size else None,
    }


def specular_mask(mi, scene, n=4):
    """Pixels whose camera rays (n x n per pixel) first meet a delta (glass, mirror) surface,
    grown by one pixel: what a particle tracer cannot show, and `caustic compare --scene`
    leaves out."""
    sensor = scene.sensors()[0]
    width, height = [int(v) for v in sensor.film().size()]
    ys, xs, sy, sx = np.meshgrid(np.arange(height), np.arange(width), np.arange(n), np.arange(n), indexing="ij")
    px = ((xs + (sx + 0.5) / n).ravel() / width).astype(np.float32)
    py = ((ys + (sy + 0.5) / n).ravel() / height).astype(np.float32)
    rays, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(px, py), mi.Point2f(0.5, 0.5))
    si = scene.ray_intersect(rays)
    delta = mi.has_flag(si.bsdf(rays).flags(), mi.BSDFFlags.Delta) & si.is_valid()
    seen = np.array(delta, dtype=bool).reshape(height, width, n * n).any(-1)
    grown = seen.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            grown |= np.roll(np.roll(seen, dy, 0), dx, 1)
    return grown


def headline_noise(half_a, half_b, mask):
    """The reference's own noise in the headline metric, sqrt(mean((a - b)^2)) / mean(b) over
    every channel of the pixels it can see: the full image averages the halves, so its noise is
    rmse(A - B) / 2."""
    keep = ~mask
    d2 = ((half_a - half_b) ** 2)[keep].mean()
    mean = (0.5 * (half_a + half_b))[keep].mean()
    return float(np.sqrt(d2) / 2.0 / mean) if mean > 0 else float("nan")


def render_scene(mi, xml, args):
    scene = mi.load_file(str(xml), spp=args.pass_spp, max_depth=args.max_depth) \
        if args.max_depth is not None else mi.load_file(str(xml), spp=args.pass_spp)
    integ = scene.integrator()
    # Light tracing (ptracer) for caustic scenes; path tracing for surfaces seen directly
    # through their glossy and delta lobes and for directly seen emitters
    # (tests/reference/lights/envmap_view.xml), which a light tracer cannot connect to the camera.
    assert any(k in str(integ) for k in ("Particle", "ptracer", "PathIntegrator", "Path")), str(integ)
    film = scene.sensors()[0].film()
    width, height = [int(v) for v in film.size()]

    sum_a = np.zeros((height, width, 3), np.float64)
    sum_b = np.zeros((height, width, 3), np.float64)
    passes = 0
    t0 = time.time()
    pass_times = []
    while True:
        for half in (0, 1):  # passes always come in pairs (A, B)
            tp = time.time()
            img = np.array(mi.render(scene, seed=passes, spp=args.pass_spp), dtype=np.float64)[..., :3]
            pass_times.append(time.time() - tp)
            (sum_a if half == 0 else sum_b)[...] += img
            passes += 1
        elapsed = time.time() - t0
        pair_time = sum(pass_times[-2:])
        if args.spp is not None:
            if passes * args.pass_spp >= args.spp:
                break
        elif elapsed + pair_time > args.budget:
            break
        print(f"  {xml.name}: {passes} passes, {passes * args.pass_spp} spp, {elapsed:.0f} s",
              file=sys.stderr, flush=True)
    seconds = time.time() - t0
    half_passes = passes // 2
    half_a, half_b = sum_a / half_passes, sum_b / half_passes
    full = (sum_a + sum_b) / passes
    mask = specular_mask(mi, scene)
    return full, half_a, half_b, {
        "relative_rmse_noise": headline_noise(half_a, half_b, mask),
        "pixels_compared": int((~mask).sum()),
        "passes": passes, "pass_spp": args.pass_spp, "spp": passes * args.pass_spp,
        "seconds": round(seconds, 1), "first_pass_seconds": round(pass_times[0], 2),
        "median_pass_seconds": round(float(np.median(pass_times)), 3),
        "width": width, "height": height,
        "integrator": "ptracer" if "Particle" in str(integ) or "ptracer" in str(integ) else "path",
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", help="scene XML files (default: all *.xml beside this script)")
    ap.add_argument("--force", action="store_true", help="re-render even if the EXR is newer than the XML")
    ap.add_argument("--budget", type=float, default=300.0, help="seconds per scene (default 300)")
    ap.add_argument("--spp", type=int, default=None, help="fixed total spp instead of a time budget")
    ap.add_argument("--pass-spp", type=int, default=64, help="spp per pass (default 64)")
    ap.add_argument("--max-depth", type=int, default=None, help="override the scene's $max_depth")
    ap.add_argument("--variant", default=os.environ.get("CAUSTIC_MITSUBA_VARIANT", "llvm_ad_rgb"))
    ap.add_argument("--threshold", type=float, default=0.01,
                    help="noise mask: pixels whose mean luminance exceeds this fraction of the 99th percentile")
    args = ap.parse_args()

    here = pathlib.Path(__file__).resolve().parent
    scenes = [pathlib.Path(s).resolve() for s in args.scenes] or sorted(here.glob("*.xml"))

    todo = []
    for xml in scenes:
        exr, js = xml.with_suffix(".exr"), xml.with_suffix(".json")
        if not args.force and exr.exists() and js.exists() and exr.stat().st_mtime > xml.stat().st_mtime:
            print(f"skip {xml.name}: {exr.name} is newer (use --force)", file=sys.stderr)
            continue
        todo.append(xml)
    if not todo:
        return

    import mitsuba as mi
    variant = args.variant
    try:
        mi.set_variant(variant)
    except Exception as e:  # no usable libLLVM: fall back to the (much slower) scalar variant
        print(f"variant {variant} unavailable ({e}); falling back to scalar_rgb", file=sys.stderr)
        variant = "scalar_rgb"
        mi.set_variant(variant)
    import drjit as dr

    for xml in todo:
        print(f"render {xml.name} with {variant} ...", file=sys.stderr, flush=True)
        full, half_a, half_b, info = render_scene(mi, xml, args)
        stats = noise_stats(half_a, half_b, args.threshold)
        stats_4x4 = noise_stats(half_a, half_b, args.threshold, block=4)
        lum = luminance(full)
        meta = {
            "scene": xml.name,
            "renderer": "Mitsuba 3",
            "mitsuba_version": mi.__version__,
            "drjit_version": dr.__version__,
            "variant": variant,
            "libllvm": os.environ.get("DRJIT_LIBLLVM_PATH") if variant.startswith("llvm") else None,
            "integrator": info["integrator"],
            "max_depth_override": args.max_depth,
            "spp": info["spp"],
            "passes": info["passes"],
            "pass_spp": info["pass_spp"],
            "seeds": f"pass k uses seed k, k = 0..{info['passes'] - 1}; half A = even k, half B = odd k",
            "seconds": info["seconds"],
            "median_pass_seconds": info["median_pass_seconds"],
            "budget_seconds": args.budget if args.spp is None else None,
            "width": info["width"],
            "height": info["height"],
            "exr": {"file": xml.with_suffix(".exr").name, "channels": "R, G, B", "type": "float32",
                    "compression": "PIZ (lossless)"},
            "image_mean_luminance": float(lum.mean()),
            "image_max_luminance": float(lum.max()),
            "pixels_zero": int((lum == 0).sum()),
            "relative_rmse_noise": info["relative_rmse_noise"],
            "relative_rmse_noise_note": "sqrt(mean((a - b)^2)) / mean(b) over every channel of the "
                                        "pixels whose camera rays do not first meet glass or a mirror "
                                        "(grown by one pixel), from the two halves",
            "pixels_compared": info["pixels_compared"],
            "noise": stats,
            "noise_4x4_blocks": {k: v for k, v in stats_4x4.items()
                                 if k in ("block", "threshold", "pixels_above_threshold", "halves_rel_rmse",
                                          "estimated_full_rel_noise", "estimated_full_energy_weighted_rel_noise",
                                          "estimated_full_rel_noise_robust")},
            "host": {"cpus": os.cpu_count(), "machine": platform.machine(), "python": platform.python_version()},
            "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "command": "tests/reference/make_references.sh " + " ".join(sys.argv[1:]),
        }
        exr = xml.with_suffix(".exr")
        js = xml.with_suffix(".json")
        tmp_exr = exr.with_name(exr.stem + ".tmp.exr")
        bmp = mi.Bitmap(full.astype(np.float32), mi.Bitmap.PixelFormat.RGB)
        bmp.write(str(tmp_exr))
        tmp_js = js.with_name(js.stem + ".tmp.json")
        tmp_js.write_text(json.dumps(meta, indent=2) + "\n")
        os.replace(tmp_js, js)
        os.replace(tmp_exr, exr)  # last, so that a complete EXR is always newer than its XML and JSON
        print(f"  wrote {exr.name}: {info['spp']} spp in {info['seconds']} s, "
              f"relative RMSE noise {100 * info['relative_rmse_noise']:.2f} %, "
              f"estimated per-pixel noise {100 * stats['estimated_full_rel_noise']:.2f} % "
              f"(energy-weighted {100 * stats['estimated_full_energy_weighted_rel_noise']:.2f} %, "
              f"4x4 blocks {100 * stats_4x4['estimated_full_rel_noise']:.2f} %)",
              file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
