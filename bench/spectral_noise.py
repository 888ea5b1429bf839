#!/usr/bin/env python3
"""Colour noise of a dispersive ball's caustic against time (issue 20; BENCHMARKS.md).

    python3 bench/spectral_noise.py [--caustic target/release/caustic] [--times 2.5,5,10,20,40]

A ball of dense flint glass (SF11, n = 1.85 at 400 nm, 1.77 at 700 nm) under a point light,
held over a diffuse floor past its focus, so that its caustic is a disc whose rim parts into
colours; rendered by `vcm --spectral` (the scene is written here, physically based) for each
time budget twice, with seeds 1 and 2. Over the caustic's disc (an ellipse of pixels inside
it):
- colour noise: the RMS difference of the two renders' chromaticities (r, g, b) / (r + g + b),
  divided by sqrt 2 (one render's own);
- luminance noise: the relative RMSE of the two renders' luminance, divided by sqrt 2.
Prints a Markdown row per budget, with the passes each render reached (the smaller of two).
No third-party Python package: the renders are written as PFM and read here.
"""
import argparse
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = """
[camera]
position = [0.0, 5.0, 6.0]
look_at = [0.0, 0.6, 0.0]
up = [0.0, 1.0, 0.0]
fov = 36.0
width = 320
height = 240
background = [0.0, 0.0, 0.0]

[render]
integrator = "vcm"
spectral = true
max_depth = 8

[materials.floor]
type = "diffuse"
reflectance = [0.8, 0.8, 0.8]

[materials.flint]
type = "dielectric"
int_ior = "sf11"

[[shapes]]
type = "rectangle"
material = "floor"
size = [20.0, 20.0, 1.0]
transform = { rotate = [-90.0, 0.0, 0.0] }

[[shapes]]
type = "sphere"
center = [0.0, 2.3, 0.0]
radius = 1.0
material = "flint"

[[lights]]
type = "point"
position = [0.0, 8.0, 0.0]
intensity = [150.0, 150.0, 150.0]
"""


def read_pfm(path):
    """Rows top to bottom of (r, g, b) triples."""
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        width, height = map(int, f.readline().split())
        order = "<" if float(f.readline()) < 0 else ">"
        data = struct.unpack(order + "%df" % (width * height * 3), f.read())
    pixels = [data[3 * i:3 * i + 3] for i in range(width * height)]
    return [pixels[(height - 1 - y) * width:(height - y) * width] for y in range(height)]


def luminance(c):
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]


def render(caustic, scene, seconds, seed, out):
    run = subprocess.run([caustic, "render", scene, "--time", str(seconds), "--seed", str(seed),
                          "-o", out], check=True, capture_output=True, text=True)
    return int(re.search(r"(\d+) passes \(", run.stdout + run.stderr).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--caustic", default=os.path.join(ROOT, "target", "release", "caustic"))
    ap.add_argument("--times", default="2.5,5,10,20,40")
    args = ap.parse_args()
    times = [float(t) for t in args.times.split(",")]
    print("load average before: %.2f %.2f %.2f" % os.getloadavg(), file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "ball.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        pairs = {}
        for seconds in times:
            images, passes = [], []
            for seed in (1, 2):
                out = os.path.join(tmp, "ball-%s-%d.pfm" % (seconds, seed))
                passes.append(render(args.caustic, scene, seconds, seed, out))
                images.append([p for row in read_pfm(out) for p in row])
            pairs[seconds] = (images, min(passes))
        # The caustic's disc, as it lies in the image: an ellipse centred at (160, 150) with
        # semi-axes 62 and 38 pixels (inside the disc, clear of its blurred edge).
        mask = [((i % 320 - 160) / 62.0) ** 2 + ((i // 320 - 150) / 38.0) ** 2 <= 1.0
                for i in range(320 * 240)]
        print("caustic: %d pixels" % sum(mask), file=sys.stderr)
        print("| time a render | passes | colour noise | luminance noise |")
        print("|---|---|---|---|")
        for seconds in times:
            (a_img, b_img), passes = pairs[seconds]
            colour = lum_diff = lum_sum = 0.0
            n = 0
            for a, b, inside in zip(a_img, b_img, mask):
                sa, sb = sum(a), sum(b)
                if not inside or sa <= 0 or sb <= 0:
                    continue
                colour += sum((ca / sa - cb / sb) ** 2 for ca, cb in zip(a, b))
                lum_diff += (luminance(a) - luminance(b)) ** 2
                lum_sum += 0.5 * (luminance(a) + luminance(b))
                n += 1
            print("| %g s | %d | %.4f | %.2f %% |" % (
                seconds, passes, math.sqrt(colour / n / 2),
                100 * math.sqrt(lum_diff / n) / (lum_sum / n) / math.sqrt(2)), flush=True)
    print("load average after: %.2f %.2f %.2f" % os.getloadavg(), file=sys.stderr)


if __name__ == "__main__":
    main()
