"""Expected values of Mitsuba 3's `bitmap` and `checkerboard` textures, for tests/reference_textures.rs.

Writes small test images into tests/reference/textures/ (with Mitsuba's own image writer, from
the pixel values below), evaluates each with `texture.eval(si)` and `texture.eval_1(si)` at a
set of texture coordinates under every filter and wrap mode, with and without `raw` and a
`to_uv` transform, and writes the results to tests/reference/textures/expected.json, which the
Rust test compares with caustic's textures. Run it with tests/reference/textures.sh.

Bitmaps are loaded with `format = "variant"` (32-bit floats), not Mitsuba's default of half
floats for 8- and 16-bit images, so that the comparison is not blurred by half-float rounding.
"""

import json
import sys
from pathlib import Path

import drjit as dr
import mitsuba as mi
import numpy as np

mi.set_variant(sys.argv[1] if len(sys.argv) > 1 else "scalar_rgb")
out = Path(__file__).resolve().parent / "textures"
out.mkdir(exist_ok=True)
rng = np.random.default_rng(20261216)


def write(name, array, **kw):
    path = out / name
    bitmap = mi.Bitmap(array, **kw)
    bitmap.write(str(path))
    return path


# The images: random texels, small enough to read by eye in a failure message.
write("rgb8.png", rng.integers(0, 256, (4, 5, 3), dtype=np.uint8))
write("rgba8.png", rng.integers(0, 256, (2, 3, 4), dtype=np.uint8))
write("grey8.png", np.arange(256, dtype=np.uint8).reshape(16, 16, 1))
write("greya8.png", rng.integers(0, 256, (3, 3, 2), dtype=np.uint8), pixel_format=mi.Bitmap.PixelFormat.YA)
write("rgb16.png", rng.integers(0, 65536, (3, 4, 3), dtype=np.uint16))
write("column8.png", rng.integers(0, 256, (3, 1, 3), dtype=np.uint8))
# JPEG: flat 16 × 16 blocks decode exactly (up to the colour conversion's rounding) in any
# conforming decoder.
blocks = rng.integers(0, 256, (2, 2, 3), dtype=np.uint8)
jpeg = np.repeat(np.repeat(blocks, 16, axis=0), 16, axis=1)
mi.Bitmap(jpeg).write(str(out / "rgb.jpg"), quality=100)
write("rgb.exr", (rng.random((3, 4, 3)) * 4.0).astype(np.float32))
write("grey.exr", (rng.random((2, 3, 1)) * 2.0).astype(np.float32), pixel_format=mi.Bitmap.PixelFormat.Y)
mi.Bitmap((rng.random((3, 4, 3)) * 3.0).astype(np.float32)).write(str(out / "rgb.hdr"))


def grid(lo, hi, n):
    return [[f32(u), f32(v)] for v in np.linspace(lo, hi, n) for u in np.linspace(lo + 0.013, hi - 0.007, n)]


def centres(w, h, step=1):
    return [[(x + 0.5) / w, (y + 0.5) / h] for y in range(0, h, step) for x in range(0, w, step)]


def f32(x):
    """Shortest text that reads back as the same 32-bit float."""
    return float(f"{float(x):.9g}")


def evaluate(texture, uvs):
    rgb, scalar = [], []
    for uv in uvs:
        si = dr.zeros(mi.SurfaceInteraction3f)
        si.uv = mi.Point2f(uv)
        rgb.append([f32(c) for c in texture.eval(si)])
        scalar.append(f32(texture.eval_1(si)))
    return rgb, scalar


cases = []
to_uv = mi.ScalarTransform4f().translate([0.3, -0.2, 0.0]).rotate([0, 0, 1], 30).scale([2.0, 1.5, 1.0])
to_uv_rows = [[float(x) for x in row] for row in np.array(to_uv.matrix)]

for file, w, h, tolerance in [
    ("rgb8.png", 5, 4, "srgb"),
    ("rgba8.png", 3, 2, "srgb"),
    ("grey8.png", 16, 16, "srgb"),
    ("greya8.png", 3, 3, "srgb"),
    ("rgb16.png", 4, 3, "srgb"),
    ("column8.png", 1, 3, "srgb"),
    ("rgb.jpg", 32, 32, "jpeg"),
    ("rgb.exr", 4, 3, "exact"),
    ("grey.exr", 3, 2, "exact"),
    ("rgb.hdr", 4, 3, "exact"),
]:
    variants = [("bilinear", "repeat", False, None)]
    if file in ("rgb8.png", "rgb.exr"):
        variants = [
            (f, m, False, None)
            for f in ("bilinear", "nearest")
            for m in ("repeat", "mirror", "clamp")
        ] + [("bilinear", "repeat", False, to_uv_rows), ("nearest", "mirror", False, to_uv_rows)]
    if file.endswith(".png"):
        variants.append(("nearest", "repeat", True, None))
    for filter_type, wrap_mode, raw, uv_rows in variants:
        props = {
            "type": "bitmap",
            "filename": str(out / file),
            "format": "variant",
            "filter_type": filter_type,
            "wrap_mode": wrap_mode,
            "raw": raw,
        }
        if uv_rows is not None:
            props["to_uv"] = to_uv
        texture = mi.load_dict(props)
        uvs = centres(max(w, 2), max(h, 2), 5 if w > 16 else 1) + grid(-1.3, 2.2, 7)
        rgb, scalar = evaluate(texture, uvs)
        cases.append({
            "kind": "bitmap",
            "file": file,
            "filter_type": filter_type,
            "wrap_mode": wrap_mode,
            "raw": raw,
            "to_uv": uv_rows,
            "tolerance": "exact" if raw and tolerance == "srgb" else tolerance,
            "uv": uvs,
            "rgb": rgb,
            "scalar": scalar,
        })

for c0, c1, uv_rows in [
    ([0.9, 0.5, 0.1], [0.1, 0.2, 0.3], None),
    ([0.4, 0.4, 0.4], [0.2, 0.2, 0.2], to_uv_rows),
]:
    props = {
        "type": "checkerboard",
        "color0": {"type": "rgb", "value": c0},
        "color1": {"type": "rgb", "value": c1},
    }
    if uv_rows is not None:
        props["to_uv"] = to_uv
    texture = mi.load_dict(props)
    uvs = grid(-1.1, 2.1, 15)
    rgb, scalar = evaluate(texture, uvs)
    cases.append({
        "kind": "checkerboard",
        "color0": c0,
        "color1": c1,
        "to_uv": uv_rows,
        "tolerance": "exact",
        "uv": uvs,
        "rgb": rgb,
        "scalar": scalar,
    })

(out / "expected.json").write_text(json.dumps({"mitsuba": mi.__version__, "cases": cases}, indent=None) + "\n")
print(f"wrote {len(cases)} cases to {out / 'expected.json'}")
