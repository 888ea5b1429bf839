#!/usr/bin/env python3
"""Render the media references of tests/media.rs with Mitsuba 3 (pip install mitsuba==3.5.0):
<name>.xml -> <name>.exr (the mean of all passes) + <name>.json (what was rendered, and the
reference's own noise from its two halves: even and odd seeds).

    python3 tests/reference/media/render_media_references.py fog_spheres --spp 32768
    python3 tests/reference/media/render_media_references.py smoke_cube --spp 16384

`--write-smoke` first writes smoke.vol, the 16³ grid smoke_cube.xml reads.
"""
import argparse
import json
import pathlib
import time

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")


def luminance(img):
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]


def block_means(l, k):
    h, w = (l.shape[0] // k) * k, (l.shape[1] // k) * k
    return l[:h, :w].reshape(h // k, k, w // k, k).mean(axis=(1, 3))


def rel_rmse(a, b):
    m = 0.5 * (a + b)
    mask = m > 0
    d = (a - b)[mask] / m[mask]
    return float(np.sqrt(np.mean(d * d)))


def write_smoke(path):
    """A soft blob of smoke, denser near its centre and banded along x (16³ voxels, one
    channel, on the unit cube), as a Mitsuba .vol file."""
    import struct
    n = 16
    x = (np.arange(n) + 0.5) / n
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    d = 6.0 * np.exp(-((X - 0.5) ** 2 + (Y - 0.4) ** 2 + (Z - 0.5) ** 2) / 0.08) * (0.6 + 0.4 * np.cos(6 * X))
    data = np.transpose(np.clip(d, 0, None).astype(np.float32), (2, 1, 0)).ravel()  # x fastest
    header = b"VOL" + bytes([3]) + struct.pack("<iiiii", 1, n, n, n, 1) + struct.pack("<6f", 0, 0, 0, 1, 1, 1)
    path.write_bytes(header + data.tobytes())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("name")
    parser.add_argument("--write-smoke", action="store_true")
    parser.add_argument("--spp", type=int, default=4096, help="samples per pixel in all")
    parser.add_argument("--pass-spp", type=int, default=256)
    args = parser.parse_args()
    here = pathlib.Path(__file__).parent
    if args.write_smoke:
        write_smoke(here / "smoke.vol")
    scene = mi.load_file(str(here / f"{args.name}.xml"))
    passes = max(2, args.spp // args.pass_spp)
    passes += passes % 2
    start = time.time()
    halves = [None, None]
    for k in range(passes):
        img = np.array(mi.render(scene, spp=args.pass_spp, seed=k), dtype=np.float64)
        halves[k % 2] = img if halves[k % 2] is None else halves[k % 2] + img
    seconds = time.time() - start
    a, b = halves[0] / (passes // 2), halves[1] / (passes // 2)
    mean = 0.5 * (a + b)
    mi.Bitmap(mean.astype(np.float32)).write(str(here / f"{args.name}.exr"))
    la, lb = luminance(a), luminance(b)
    # The full image is the mean of the halves: its noise is rmse(a - b) / 2.
    info = {
        "scene": f"{args.name}.xml",
        "renderer": "Mitsuba 3",
        "mitsuba_version": mi.__version__,
        "variant": "scalar_rgb",
        "integrator": "volpath",
        "spp": passes * args.pass_spp,
        "passes": passes,
        "pass_spp": args.pass_spp,
        "seeds": f"pass k uses seed k, k = 0..{passes - 1}; half A = even k, half B = odd k",
        "seconds": round(seconds, 1),
        "width": int(mean.shape[1]),
        "height": int(mean.shape[0]),
        "image_mean": [float(v) for v in mean.reshape(-1, 3).mean(axis=0)],
        "image_mean_luminance": float(luminance(mean).mean()),
        "relative_rmse_noise": rel_rmse(la, lb) / 2.0,
        "relative_rmse_noise_4x4_blocks": rel_rmse(block_means(la, 4), block_means(lb, 4)) / 2.0,
        "relative_rmse_noise_note": "sqrt(mean(((a - b) / m)^2)) / 2 over the luminance of the pixels (or 4x4 block means) where m = (a + b) / 2 > 0, a and b the two halves: the noise of the full image",
        "mean_luminance_noise": float(abs(la.mean() - lb.mean()) / (la.mean() + lb.mean())),
    }
    (here / f"{args.name}.json").write_text(json.dumps(info, indent=2) + "\n")
    print(json.dumps(info, indent=2))


if __name__ == "__main__":
    main()
