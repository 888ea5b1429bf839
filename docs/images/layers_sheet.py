#!/usr/bin/env python3
"""A contact sheet of a caustic multi-layer EXR (docs/layers.md): the image and every layer,
tonemapped for viewing, labelled, four to a row.

    pip install OpenEXR Pillow numpy
    python3 docs/images/layers_sheet.py seed.exr sheet.png [EXPOSURE]
"""
import sys

import numpy as np
import OpenEXR
from PIL import Image, ImageDraw

ORDER = ["image", "direct", "caustic", "indirect", "specular", "emission",
         "albedo", "normal", "depth", "position", "variance"]


def srgb(x):
    x = np.clip(x, 0, None)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)


def stretch(a, mask):
    """Maps the 1st..99th percentile of the pixels under `mask` to 0..1."""
    v = a[mask]
    lo, hi = np.percentile(v, 1, axis=0), np.percentile(v, 99, axis=0)
    return np.clip((a - lo) / np.maximum(hi - lo, 1e-6), 0, 1) * mask[..., None]


def view(name, a, exposure):
    """The displayable picture of a layer, as docs/layers.md describes it."""
    if name == "normal":
        return 0.5 * (a + 1)
    if name in ("depth", "position"):
        seen = np.any(a != 0, axis=-1)
        # Depth on a log scale: a floor running to the horizon would flatten everything else.
        out = stretch(np.log(np.where(a > 0, a, 1)) if name == "depth" else a, seen)
        if name == "depth":
            out = np.repeat(1 - out, 3, axis=-1) * seen[..., None]
        return out
    if name == "variance":
        return srgb(np.sqrt(np.clip(a, 0, None)) * exposure * 4)
    if name == "albedo":
        return srgb(a)
    return srgb(a * exposure)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    exposure = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    layers = {}
    for key, channel in OpenEXR.File(src).channels().items():
        a = np.asarray(channel.pixels, dtype=np.float64)
        a = a[..., None] if a.ndim == 2 else a
        name = "image" if key == "RGB" else key.split(".")[0]
        layers[name] = a
    names = [n for n in ORDER if n in layers]
    h, w = layers["image"].shape[:2]
    cols, label = 4, 18
    rows = (len(names) + cols - 1) // cols
    sheet = Image.new("RGB", (cols * w, rows * (h + label)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, name in enumerate(names):
        pixels = np.clip(view(name, layers[name], exposure), 0, 1)
        tile = Image.fromarray((pixels * 255 + 0.5).astype(np.uint8))
        x, y = (i % cols) * w, (i // cols) * (h + label)
        sheet.paste(tile, (x, y + label))
        draw.text((x + 4, y + 3), name, fill=(0, 0, 0))
    sheet.save(dst, optimize=True)


if __name__ == "__main__":
    main()
