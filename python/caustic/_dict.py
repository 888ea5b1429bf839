"""Mitsuba 3 scene dicts (``mi.load_dict``'s format) written out as Mitsuba XML.

caustic reads a dict by turning it into the XML it stands for and giving that to the XML
reader, so both forms mean the same thing and fail the same way. The rules are Mitsuba's:

- ``{"type": "scene", KEY: {...}, ...}``: each child dict with a ``"type"`` is an object
  (shape, bsdf, emitter, sensor, film, rfilter, sampler, integrator, texture, ...), its
  category known from its plugin type; a top-level child's key is its ``id``, so a
  ``{"type": "ref", "id": KEY}`` can name it; an ``"id"`` entry sets the id explicitly.
- Values: ``bool`` is ``<boolean>``, ``int`` ``<integer>``, ``float`` ``<float>``, ``str``
  ``<string>``, three numbers a ``<point>``, ``{"type": "rgb", "value": ...}`` an ``<rgb>``,
  ``{"type": "spectrum", "value": ...}`` a ``<spectrum>``, and a transform
  (``ScalarTransform4f``, Mitsuba's own ``mi.ScalarTransform4f``, or a 4x4 nested list) a
  ``<transform>`` holding its ``<matrix>``.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Sequence, Tuple, Union
from xml.sax.saxutils import quoteattr

from ._native import SceneError

# The XML element of each Mitsuba 3 plugin type (its category), as `mi.load_dict` finds it in
# the plugin registry. Types caustic does not support are listed too, so that the reader can
# say why it refuses them rather than the dict reader calling them unknown.
CATEGORY: Dict[str, str] = {}
for _tag, _types in {
    "shape": "sphere rectangle cube cylinder disk obj ply serialized shapegroup instance "
    "bsplinecurve linearcurve sdfgrid ellipsoids ellipsoidsmesh",
    "bsdf": "diffuse dielectric thindielectric roughdielectric conductor roughconductor "
    "plastic roughplastic twosided principled principledthin bumpmap normalmap mask "
    "blendbsdf null polarizer retarder circular measured measured_polarized pplastic "
    "hair",
    "emitter": "point spot area constant envmap directional directionalarea projector",
    "sensor": "perspective thinlens orthographic radiancemeter irradiancemeter distant "
    "batch",
    "film": "hdrfilm specfilm",
    "rfilter": "box tent gaussian mitchell catmullrom lanczos",
    "sampler": "independent stratified multijitter orthogonal ldsampler",
    "integrator": "path direct ptracer photon volpath volpathmis prb prb_basic "
    "prbvolpath direct_projective prb_projective aov stokes moment depth",
    "texture": "bitmap checkerboard mesh_attribute volume",
    "medium": "homogeneous heterogeneous",
    "phase": "isotropic hg rayleigh sggx blendphase tabphase",
    "volume": "constvolume gridvolume",
}.items():
    for _type in _types.split():
        CATEGORY[_type] = _tag

# Property dicts: a dict of one of these types is a value, not an object.
PROPERTY_TYPES = ("rgb", "spectrum", "ref")


def dict_error(key: str, message: str) -> SceneError:
    """The error for a dict that cannot be written as a scene at all: it has no XML line, so
    ``line`` and ``column`` are 0 and ``field`` is the key path."""
    err = SceneError(f"<dict>: {key}: {message}")
    err.file = "<dict>"
    err.line = 0
    err.column = 0
    err.field = key
    err.message = message
    return err


def _hybrid(method):
    """A method callable on the class (acting on the identity) or on an instance."""

    class Hybrid:
        def __get__(self, obj, cls):
            target = obj if obj is not None else cls()

            def bound(*args, **kwargs):
                return method(target, *args, **kwargs)

            bound.__doc__ = method.__doc__
            bound.__name__ = method.__name__
            return bound

    return Hybrid()


Matrix = List[List[float]]


def _matmul(a: Matrix, b: Matrix) -> Matrix:
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def _vec3(v: Any, what: str) -> Tuple[float, float, float]:
    try:
        if isinstance(v, (int, float)):
            return (float(v),) * 3
        x, y, z = (float(c) for c in v)
        return x, y, z
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be three numbers, found {v!r}") from None


def _normalize(v: Sequence[float]) -> Tuple[float, float, float]:
    n = math.sqrt(sum(c * c for c in v))
    if n == 0.0:
        raise ValueError("a zero-length vector cannot be normalized")
    return v[0] / n, v[1] / n, v[2] / n


def _cross(a: Sequence[float], b: Sequence[float]) -> Tuple[float, float, float]:
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


class ScalarTransform4f:
    """A 4x4 affine transform with the constructors of Mitsuba's ``mi.ScalarTransform4f``.

    Each constructor works on the class (``ScalarTransform4f.translate([0, 1, 0])``) or on a
    transform, composing on the right as Mitsuba 3 does
    (``T().translate(v).scale(s)`` scales first, then translates); ``a @ b`` composes too.
    ``rotate`` takes degrees; ``look_at`` is Mitsuba's (the camera looks along +z towards
    ``target``, +y near ``up``).
    """

    def __init__(self, matrix: Union[Matrix, None] = None):
        if matrix is None:
            matrix = [[float(i == j) for j in range(4)] for i in range(4)]
        self.matrix = [[float(v) for v in row] for row in matrix]
        if len(self.matrix) != 4 or any(len(r) != 4 for r in self.matrix):
            raise ValueError("a transform is a 4x4 matrix")

    def __matmul__(self, other: "ScalarTransform4f") -> "ScalarTransform4f":
        return ScalarTransform4f(_matmul(self.matrix, _matrix_of(other)))

    def __repr__(self) -> str:
        return f"ScalarTransform4f({self.matrix!r})"

    @_hybrid
    def translate(self, v) -> "ScalarTransform4f":
        """Moves by ``v``."""
        x, y, z = _vec3(v, "translate")
        return self @ ScalarTransform4f(
            [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]
        )

    @_hybrid
    def scale(self, v) -> "ScalarTransform4f":
        """Scales by ``v`` (one number, or one per axis)."""
        x, y, z = _vec3(v, "scale")
        return self @ ScalarTransform4f(
            [[x, 0, 0, 0], [0, y, 0, 0], [0, 0, z, 0], [0, 0, 0, 1]]
        )

    @_hybrid
    def rotate(self, axis, angle: float) -> "ScalarTransform4f":
        """Rotates by ``angle`` degrees about ``axis`` (right-handed)."""
        x, y, z = _normalize(_vec3(axis, "rotate axis"))
        a = math.radians(float(angle))
        c, s = math.cos(a), math.sin(a)
        t = 1.0 - c
        return self @ ScalarTransform4f(
            [
                [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0],
                [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0],
                [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0],
                [0, 0, 0, 1],
            ]
        )

    @_hybrid
    def look_at(self, origin, target, up) -> "ScalarTransform4f":
        """A camera at ``origin`` looking at ``target``, ``up`` towards the image's top."""
        o = _vec3(origin, "origin")
        d = _normalize([t - s for t, s in zip(_vec3(target, "target"), o)])
        left = _cross(_normalize(_vec3(up, "up")), d)
        if sum(c * c for c in left) == 0.0:
            raise ValueError("look_at: up is parallel to the viewing direction")
        left = _normalize(left)
        new_up = _cross(d, left)
        return self @ ScalarTransform4f(
            [
                [left[0], new_up[0], d[0], o[0]],
                [left[1], new_up[1], d[1], o[1]],
                [left[2], new_up[2], d[2], o[2]],
                [0, 0, 0, 1],
            ]
        )


def _matrix_of(value: Any) -> Matrix:
    """The 4x4 matrix of a transform value, or ValueError."""
    m = getattr(value, "matrix", value)
    if hasattr(m, "tolist"):  # numpy arrays, and Mitsuba's matrices through numpy
        m = m.tolist()
    try:
        rows = [[float(v) for v in row] for row in m]
    except TypeError:
        try:  # drjit matrices are indexed m[i][j] but not iterable as rows
            rows = [[float(m[i][j]) for j in range(4)] for i in range(4)]
        except Exception:
            raise ValueError(f"not a 4x4 transform: {value!r}") from None
    if len(rows) != 4 or any(len(r) != 4 for r in rows):
        raise ValueError(f"not a 4x4 transform: {value!r}")
    return rows


def _is_transform(value: Any) -> bool:
    if isinstance(value, ScalarTransform4f) or type(value).__name__.endswith("Transform4f"):
        return True
    if isinstance(value, (list, tuple)) and len(value) == 4:
        return all(isinstance(r, (list, tuple)) and len(r) == 4 for r in value)
    return hasattr(value, "shape") and tuple(getattr(value, "shape")) == (4, 4)


def _number(v: Any) -> str:
    return repr(float(v))


def _numbers(v: Any, key: str) -> str:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return _number(v)
    try:
        return ", ".join(_number(c) for c in v)
    except (TypeError, ValueError):
        raise dict_error(key, f"expected numbers, found {v!r}") from None


class _Writer:
    def __init__(self) -> None:
        self.lines: List[str] = []
        self.paths: Dict[int, str] = {}

    def line(self, depth: int, text: str, path: str) -> None:
        self.lines.append("    " * depth + text)
        self.paths[len(self.lines)] = path

    def object(
        self, d: Mapping[str, Any], path: str, depth: int, name: str, top_id: str
    ) -> None:
        kind = d.get("type")
        if not isinstance(kind, str):
            raise dict_error(path or "type", 'an object needs a "type" string')
        tag = CATEGORY.get(kind)
        if tag is None:
            raise dict_error(
                f"{path}.type" if path else "type",
                f'unknown plugin type "{kind}" (not a Mitsuba 3 plugin caustic knows)',
            )
        attrs = f" type={quoteattr(kind)}"
        ident = d.get("id", top_id)
        if ident:
            attrs += f" id={quoteattr(str(ident))}"
        if name:
            attrs += f" name={quoteattr(name)}"
        self.line(depth, f"<{tag}{attrs}>", path)
        self.children(d, path, depth + 1, top_level=False)
        self.line(depth, f"</{tag}>", path)

    def children(
        self, d: Mapping[str, Any], path: str, depth: int, top_level: bool
    ) -> None:
        for key, value in d.items():
            if key in ("type", "id"):
                continue
            if not isinstance(key, str):
                raise dict_error(path, f"keys must be strings, found {key!r}")
            sub = f"{path}.{key}" if path else key
            if isinstance(value, Mapping) and value.get("type") not in PROPERTY_TYPES:
                # A top-level object's key is its id; a nested one's its name.
                if top_level:
                    self.object(value, sub, depth, "", key)
                else:
                    self.object(value, sub, depth, key, "")
            else:
                self.property(key, value, sub, depth)

    def property(self, key: str, value: Any, path: str, depth: int) -> None:
        name = quoteattr(key)
        if isinstance(value, Mapping):
            kind = value["type"]
            if kind == "ref":
                ident = value.get("id")
                if not isinstance(ident, str):
                    raise dict_error(path, 'a "ref" needs an "id" string')
                self.line(depth, f"<ref name={name} id={quoteattr(ident)}/>", path)
                return
            if "value" not in value:
                raise dict_error(path, f'an "{kind}" needs a "value"')
            extra = set(value) - {"type", "value"}
            if extra:
                raise dict_error(path, f'an "{kind}" takes only "type" and "value", found {sorted(extra)}')
            v = value["value"]
            if kind == "spectrum" and not isinstance(v, (int, float)):
                # wavelength:value pairs, which the reader refuses with its own message
                try:
                    v = ", ".join(f"{_number(w)}:{_number(x)}" for w, x in v)
                except (TypeError, ValueError):
                    raise dict_error(path, f"a spectrum value is a number or (wavelength, value) pairs, found {v!r}") from None
                self.line(depth, f"<spectrum name={name} value={quoteattr(v)}/>", path)
                return
            self.line(depth, f"<{kind} name={name} value={quoteattr(_numbers(v, path))}/>", path)
        elif isinstance(value, bool):
            self.line(depth, f'<boolean name={name} value="{str(value).lower()}"/>', path)
        elif isinstance(value, int):
            self.line(depth, f'<integer name={name} value="{value}"/>', path)
        elif isinstance(value, float):
            self.line(depth, f"<float name={name} value={quoteattr(_number(value))}/>", path)
        elif isinstance(value, str):
            self.line(depth, f"<string name={name} value={quoteattr(value)}/>", path)
        elif _is_transform(value):
            try:
                m = _matrix_of(value)
            except ValueError as e:
                raise dict_error(path, str(e)) from None
            flat = " ".join(_number(v) for row in m for v in row)
            self.line(depth, f"<transform name={name}>", path)
            self.line(depth + 1, f'<matrix value="{flat}"/>', path)
            self.line(depth, "</transform>", path)
        else:
            try:
                values = [float(v) for v in value]
            except (TypeError, ValueError):
                raise dict_error(path, f"cannot be written as a scene value: {value!r}") from None
            if len(values) != 3:
                raise dict_error(path, f"a point or vector has three numbers, found {len(values)}")
            self.line(
                depth,
                f"<point name={name} value={quoteattr(', '.join(_number(v) for v in values))}/>",
                path,
            )


def dict_to_xml(scene: Mapping[str, Any], with_paths: bool = False):
    """The Mitsuba 3 XML a scene dict stands for.

    With ``with_paths``, also returns a dict from each XML line (1-based) to the key path in
    the dict that wrote it, which ``load_dict`` uses to name the offending key in errors.
    """
    if not isinstance(scene, Mapping) or scene.get("type") != "scene":
        raise dict_error("type", 'a scene dict has "type": "scene" at its top')
    w = _Writer()
    w.line(0, '<scene version="3.0.0">', "")
    w.children(scene, "", 1, top_level=True)
    w.line(0, "</scene>", "")
    xml = "\n".join(w.lines) + "\n"
    return (xml, w.paths) if with_paths else xml
