#!/usr/bin/env python3
"""Tonemap reference EXRs to PNGs for looking at them (PNGs are not committed).

    ~/.cache/caustic-mitsuba-venv/bin/python tests/reference/preview.py OUT_DIR [file.exr ...]

Exposure: the 99.5th percentile of luminance maps to 0.8, then gamma 2.2, clipped.
Uses Mitsuba's scalar_rgb variant only for EXR reading and PNG writing (no LLVM needed).
"""
import pathlib
import sys

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")
out = pathlib.Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
here = pathlib.Path(__file__).resolve().parent
for f in [pathlib.Path(p) for p in sys.argv[2:]] or sorted(here.glob("*.exr")):
    a = np.array(mi.Bitmap(str(f)), dtype=np.float64)[..., :3]
    lum = 0.2126 * a[..., 0] + 0.7152 * a[..., 1] + 0.0722 * a[..., 2]
    scale = 0.8 / max(np.percentile(lum, 99.5), 1e-12)
    png = np.clip(a * scale, 0, 1) ** (1 / 2.2)
    dst = out / (f.stem + ".png")
    mi.Bitmap((png * 255 + 0.5).astype(np.uint8)).write(str(dst))
    print(dst)
