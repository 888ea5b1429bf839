"""Checks with the Mitsuba 3 Python package that Mitsuba reads the suite's serialized meshes as
caustic does: vertex and triangle counts and bounds of every mesh (the numbers caustic's
reader gives are printed by `cargo test --test integration mitsuba_scenes::serialized -- --nocapture`).

    source ~/.cache/caustic-mitsuba-venv/bin/activate
    python tests/mitsuba_scenes/check_serialized.py
"""
import os
import sys

import mitsuba as mi

mi.set_variant("scalar_rgb")
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes")
# (file, shape_index, vertices, triangles, bounds min, bounds max): caustic's figures.
expected = [
    ("ball_and_tile.serialized", 0, 258, 512, (-1, -1, -1), (1, 1, 1)),
    ("ball_and_tile.serialized", 1, 4, 2, (-1, -1, 0), (1, 1, 0)),
    ("faceted_double.serialized", 0, 258, 512, (-1, -1, -1), (1, 1, 1)),
]
failed = 0
for name, index, vertices, triangles, lo, hi in expected:
    shape = mi.load_dict({"type": "serialized", "filename": os.path.join(here, name), "shape_index": index})
    b = shape.bbox()
    got = (shape.vertex_count(), shape.face_count(), tuple(b.min), tuple(b.max))
    ok = got[0] == vertices and got[1] == triangles and all(
        abs(a - e) < 1e-6 for a, e in zip(got[2] + got[3], lo + hi)
    )
    print(f"{name}@{index}: Mitsuba reads {got[0]} vertices, {got[1]} triangles, bounds {got[2]}..{got[3]}: {'ok' if ok else 'DIFFERENT'}")
    failed += not ok
    if index == 0 and name.startswith("ball"):
        # Mitsuba computes the vertex normals of a mesh without any: they must be unit and
        # point outwards on this sphere (what caustic computes, angle-weighted).
        import drjit as dr
        params = mi.traverse(shape)
        n = params["vertex_normals"]
        p = params["vertex_positions"]
        dots = [n[3 * i] * p[3 * i] + n[3 * i + 1] * p[3 * i + 1] + n[3 * i + 2] * p[3 * i + 2] for i in range(vertices)]
        print(f"  vertex normals: min cos to the radius {min(dots):.6f}")
sys.exit(1 if failed else 0)
