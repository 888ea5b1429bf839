"""caustic: renders transparent objects and the caustics they cast, from Python.

>>> import caustic
>>> image, stats = caustic.render("scenes/seed-spheres.toml")   # doctest: +SKIP
>>> image.shape, image.dtype                                     # doctest: +SKIP
((480, 640, 3), dtype('float32'))

``render`` takes a scene file (caustic TOML, or Mitsuba 3 XML by its ``.xml`` extension), the
name of a built-in scene (``builtin_scenes()``), a Mitsuba-style dict (``load_dict``), or a
``Scene`` loaded before. The image is linear RGB, ``float32``, height x width x 3.
"""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._dict import ScalarTransform4f, dict_to_xml
from ._native import Scene, SceneError, builtin_scenes

__all__ = [
    "Scene",
    "SceneError",
    "ScalarTransform4f",
    "builtin_scenes",
    "dict_to_xml",
    "load_dict",
    "load_file",
    "load_string",
    "read_exr",
    "render",
    "save_image",
]

DICT_SOURCE = "<dict>"


def load_file(path: Union[str, os.PathLike]) -> Scene:
    """Loads a scene file, or a built-in scene by name, as ``caustic render`` does.

    Raises ``SceneError`` (with ``file``, ``line``, ``column`` and ``field``) for a file that
    does not parse or validate, and ``FileNotFoundError`` for a missing one.
    """
    return _native.load_file(os.fspath(path))


def load_string(text: str, format: str = "xml", name: str = "<string>") -> Scene:
    """Reads a scene from text: ``format`` is ``"xml"`` (Mitsuba 3) or ``"toml"``."""
    return _native.load_string(text, format, name)


def load_dict(scene: Mapping[str, Any]) -> Scene:
    """Loads a scene given as a dict with the keys of Mitsuba 3's ``mi.load_dict``.

    The dict is written out as Mitsuba XML (``dict_to_xml``) and read by the same reader as
    ``.xml`` files, so a dict means exactly what the equivalent file means and supports the
    same subset (docs/mitsuba.md). Errors are ``SceneError`` with ``file = "<dict>"`` and
    ``field`` the key path in the dict (``"ball.bsdf.int_ior"``); ``line`` and ``column`` point
    into ``dict_to_xml(scene)``.
    """
    xml, paths = dict_to_xml(scene, with_paths=True)
    try:
        return _native.load_string(xml, "xml", DICT_SOURCE)
    except SceneError as e:
        raise _located_in_dict(e, paths) from None


def _located_in_dict(e: SceneError, paths: Mapping[int, str]) -> SceneError:
    """The error with its ``field`` given as the dict key path of the XML line it names."""
    key = paths.get(e.line)
    err = SceneError(str(e) if key is None else f"{DICT_SOURCE}: {key}: {e.message}")
    err.file = e.file
    err.line = e.line
    err.column = e.column
    err.field = e.field if key is None else key
    err.message = e.message
    return err


def _scene(scene: Union[Scene, str, os.PathLike, Mapping[str, Any]]) -> Scene:
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Mapping):
        return load_dict(scene)
    if isinstance(scene, (str, os.PathLike)):
        return load_file(scene)
    raise TypeError(
        f"scene must be a path, a built-in scene's name, a dict or a caustic.Scene, "
        f"not {type(scene).__name__}"
    )


def render(
    scene: Union[Scene, str, os.PathLike, Mapping[str, Any]],
    *,
    spp: Optional[int] = None,
    passes: Optional[int] = None,
    time: Optional[float] = None,
    until: Optional[float] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    photons: Optional[int] = None,
) -> Tuple[np.ndarray, dict]:
    """Renders ``scene`` and returns ``(image, stats)``.

    ``image`` is the linear RGB image (the mean of the passes), a ``float32`` NumPy array of
    shape (height, width, 3); ``stats`` the counts and timings ``caustic render --json`` prints
    (photons emitted and stored, rays traced, ``times`` in milliseconds) with ``passes``,
    ``stopped``, ``error_estimate`` and ``radius``. ``spp``, ``seed``, ``width``, ``height``
    and ``photons`` override the scene's values; ``passes``, ``time`` (seconds) and ``until``
    (a relative error) are ``caustic render``'s ``--passes``, ``--time`` and ``--until``;
    ``threads`` is the worker count (default: one per core).

    The GIL is released while rendering, so other Python threads run; Ctrl-C raises
    ``KeyboardInterrupt`` at once and cancels the render, which stops at the end of the pass
    in flight.
    """
    loaded = _scene(scene)
    pixels, h, w, c, stats = _native.render(
        loaded,
        spp=spp,
        passes=passes,
        time=time,
        until=until,
        seed=seed,
        threads=threads,
        width=width,
        height=height,
        photons=photons,
    )
    image = np.frombuffer(pixels, dtype=np.float32).reshape(h, w, c)
    stats = json.loads(stats)
    stats["scene"] = loaded.source
    return image, stats


def save_image(
    image: np.ndarray, path: Union[str, os.PathLike], exposure: float = 0.0
) -> None:
    """Writes an H x W x 3 linear image as ``caustic render`` writes its output.

    The extension picks the format: ``.exr`` (OpenEXR) and ``.pfm`` keep the 32-bit float
    values; ``.png`` is 8-bit sRGB after multiplying by ``2**exposure`` and clamping. The file
    is written to a temporary name and renamed into place when complete.
    """
    array = np.ascontiguousarray(image, dtype=np.float32)
    if array.ndim != 3 or array.shape[2] != 3:
        raise ValueError(f"expected an H x W x 3 image, found shape {array.shape}")
    height, width, _ = array.shape
    _native.save_image(array.tobytes(), height, width, os.fspath(path), float(exposure))


def read_exr(path: Union[str, os.PathLike]) -> np.ndarray:
    """Reads an OpenEXR image's R, G and B channels as an H x W x 3 ``float32`` array."""
    pixels, height, width = _native.read_exr(os.fspath(path))
    return np.frombuffer(pixels, dtype=np.float32).reshape(height, width, 3)
