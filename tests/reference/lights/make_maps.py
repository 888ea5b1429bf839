#!/usr/bin/env python3
"""Write the images the light scenes use (run once; the outputs are committed):

- sky.exr: a 64 x 32 equirectangular environment, linear RGB: a sky whose colour changes
  with both image axes (so that any flip or turn of the mapping shows), a dim ground, and a
  bright small "sun" at column 40, row 9 (radiance 400).
- slide.png: a 12 x 8 sRGB image for the projector: a bright upper-left quadrant, a coloured
  stripe, a dark pixel pattern elsewhere.
- glow.png: an 8 x 8 sRGB image for the textured area light.

Run through the Mitsuba virtual environment (numpy and mitsuba's Bitmap writer):
    ~/.cache/caustic-mitsuba-venv/bin/python tests/reference/lights/make_maps.py
"""
import pathlib

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")
here = pathlib.Path(__file__).resolve().parent

w, h = 64, 32
u = (np.arange(w) + 0.5) / w
v = (np.arange(h) + 0.5) / h
uu, vv = np.meshgrid(u, v)
sky = np.zeros((h, w, 3), np.float32)
sky[..., 0] = 0.2 + 0.8 * uu
sky[..., 1] = 0.3 + 0.4 * (1.0 - vv)
sky[..., 2] = 0.4 + 0.6 * np.abs(np.sin(2 * np.pi * uu))
ground = vv > 0.55
sky[ground] = [0.15, 0.12, 0.1]
sky[9, 40] = [400.0, 380.0, 330.0]
sky[9, 41] = [100.0, 95.0, 80.0]
mi.Bitmap(sky, mi.Bitmap.PixelFormat.RGB).write(str(here / "sky.exr"))

slide = np.full((8, 12, 3), 30, np.uint8)
slide[:4, :6] = [250, 240, 200]
slide[5, :] = [40, 200, 60]
slide[::2, 9::2] = [200, 30, 30]
mi.Bitmap(slide, mi.Bitmap.PixelFormat.RGB).write(str(here / "slide.png"))

glow = np.zeros((8, 8, 3), np.uint8)
glow[..., 0] = np.linspace(40, 255, 8)[None, :]
glow[..., 1] = np.linspace(255, 40, 8)[:, None]
glow[..., 2] = 90
glow[2:4, 5:7] = 255
mi.Bitmap(glow, mi.Bitmap.PixelFormat.RGB).write(str(here / "glow.png"))
