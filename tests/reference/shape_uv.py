"""Mitsuba 3's texture coordinates and tangents on each shape, for tests/reference_uv.rs.

For each case a one-shape Mitsuba scene (written as XML, with its mesh files beside it in
tests/reference/uv/) is intersected with random rays, and each hit's distance, `uv`, `dp_du`
and `dp_dv` are written to tests/reference/uv/expected.json together with the XML. The Rust
test reads the same XML with caustic's Mitsuba reader, traces the same rays and compares.
Run it with tests/reference/textures.sh.
"""

import json
import sys
from pathlib import Path

import drjit as dr
import mitsuba as mi
import numpy as np

mi.set_variant(sys.argv[1] if len(sys.argv) > 1 else "scalar_rgb")
out = Path(__file__).resolve().parent / "uv"
out.mkdir(exist_ok=True)
rng = np.random.default_rng(7)


def f32(x):
    return float(f"{float(x):.9g}")


# Meshes: a quad with texture coordinates (OBJ, v counted from the bottom as OBJ does) and the
# same with (u, v) in PLY, and a PLY without them.
(out / "quad.obj").write_text(
    "v -1 -1 0\nv 1 -1 0.2\nv 1 1 0\nv -1 1 -0.3\n"
    "vt 0.1 0.2\nvt 0.9 0.1\nvt 0.8 0.7\nvt 0.2 0.95\n"
    "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
)
ply_header = (
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\n{uv}element face 2\nproperty list uchar int vertex_indices\nend_header\n"
)
corners = [(-1, -1, 0), (1, -1, 0.2), (1, 1, 0), (-1, 1, -0.3)]
uvs = [(0.1, 0.2), (0.9, 0.1), (0.8, 0.7), (0.2, 0.95)]
(out / "quad_uv.ply").write_text(
    ply_header.format(uv="property float u\nproperty float v\n")
    + "".join(f"{x} {y} {z} {u} {v}\n" for (x, y, z), (u, v) in zip(corners, uvs))
    + "3 0 1 2\n3 0 2 3\n"
)
(out / "quad.ply").write_text(
    ply_header.format(uv="") + "".join(f"{x} {y} {z}\n" for x, y, z in corners) + "3 0 1 2\n3 0 2 3\n"
)

SCENE = """<scene version="3.0.0">
    <sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="5" z="5"/></emitter>
    {shape}
</scene>
"""

PLACE = """<transform name="to_world">
            <scale x="{sx}" y="{sy}" z="{sz}"/>
            <rotate x="1" angle="{ax}"/><rotate y="1" angle="{ay}"/><rotate z="1" angle="{az}"/>
            <translate x="0.3" y="-0.2" z="0.1"/>
        </transform>"""

cases = {
    "sphere": '<shape type="sphere"><point name="center" x="0.2" y="-0.1" z="0.3"/><float name="radius" value="1.3"/></shape>',
    "sphere_scaled": '<shape type="sphere">' + PLACE.format(sx=1.5, sy=1.5, sz=1.5, ax=0, ay=0, az=0) + "</shape>",
    "rectangle": '<shape type="rectangle">' + PLACE.format(sx=1.5, sy=0.7, sz=1, ax=20, ay=-35, az=50) + "</shape>",
    "rectangle_flipped": '<shape type="rectangle"><boolean name="flip_normals" value="true"/>' + PLACE.format(sx=1.5, sy=0.7, sz=1, ax=20, ay=-35, az=50) + "</shape>",
    "disk": '<shape type="disk">' + PLACE.format(sx=1.2, sy=0.8, sz=1, ax=-10, ay=60, az=5) + "</shape>",
    "cube": '<shape type="cube">' + PLACE.format(sx=0.5, sy=1.0, sz=1.5, ax=30, ay=10, az=-45) + "</shape>",
    "cylinder": '<shape type="cylinder"><float name="radius" value="0.7"/>' + PLACE.format(sx=1, sy=1, sz=1.5, ax=15, ay=25, az=35) + "</shape>",
    "cylinder_p0_p1": '<shape type="cylinder"><point name="p0" x="0.1" y="0.2" z="-1"/><point name="p1" x="0.1" y="0.2" z="1.5"/><float name="radius" value="0.6"/></shape>',
    "obj": '<shape type="obj"><string name="filename" value="quad.obj"/>' + PLACE.format(sx=1.2, sy=1, sz=1, ax=10, ay=20, az=30) + "</shape>",
    "obj_unflipped": '<shape type="obj"><string name="filename" value="quad.obj"/><boolean name="flip_tex_coords" value="false"/></shape>',
    "ply_uv": '<shape type="ply"><string name="filename" value="quad_uv.ply"/>' + PLACE.format(sx=1, sy=1.3, sz=1, ax=-20, ay=0, az=70) + "</shape>",
    "ply": '<shape type="ply"><string name="filename" value="quad.ply"/>' + PLACE.format(sx=1, sy=1.3, sz=1, ax=-20, ay=0, az=70) + "</shape>",
}

# A shape group placed by an instance: a cube and a mesh with texture coordinates.
cases["instance"] = (
    '<shape type="shapegroup" id="group"><shape type="cube">'
    + PLACE.format(sx=0.4, sy=0.4, sz=0.4, ax=10, ay=0, az=0)
    + '</shape><shape type="obj"><string name="filename" value="quad.obj"/></shape></shape>'
    '<shape type="instance"><ref id="group"/>'
    + PLACE.format(sx=1.2, sy=0.8, sz=1.1, ax=25, ay=-15, az=40)
    + "</shape>"
)

# A sphere turned by its to_world (the turn places its texture coordinates).
cases["sphere_rotated"] = (
    '<shape type="sphere"><transform name="to_world">'
    '<rotate z="1" angle="70"/><rotate y="1" angle="-25"/><rotate x="1" angle="40"/>'
    '<scale value="1.1"/><translate x="0.1" y="0.2" z="-0.3"/></transform></shape>'
)

result = []
for name, shape in cases.items():
    xml = SCENE.format(shape=shape)
    scene = mi.load_string(xml.replace('value="quad', f'value="{out}/quad'))
    bbox = scene.bbox()
    centre, extent = np.array(bbox.center()), float(dr.norm(bbox.extents()))
    hits = []
    for _ in range(4000):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        target = centre + (rng.random(3) - 0.5) * extent * 0.8
        o = target - d * 10.0
        si = scene.ray_intersect(mi.Ray3f(mi.Point3f(o), mi.Vector3f(d)))
        if not si.is_valid():
            continue
        hits.append({
            "o": [f32(x) for x in o],
            "d": [f32(x) for x in d],
            "t": f32(si.t),
            "uv": [f32(x) for x in si.uv],
            "dp_du": [f32(x) for x in si.dp_du],
            "dp_dv": [f32(x) for x in si.dp_dv],
        })
        if len(hits) == 60:
            break
    result.append({"name": name, "xml": xml, "hits": hits})
    print(f"{name}: {len(hits)} hits")

(out / "expected.json").write_text(json.dumps({"mitsuba": mi.__version__, "cases": result}) + "\n")
