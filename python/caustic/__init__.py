"""caustic: renders transparent objects and the caustics they cast, from Python.

>>> import caustic
>>> image, stats = caustic.render("scenes/seed-spheres.toml")   # doctest: +SKIP
>>> image.shape, image.dtype                                     # doctest: +SKIP
((480, 640, 3), dtype('float32'))

``render`` takes a scene file (caustic TOML, or Mitsuba 3 XML by its ``.xml`` extension), the
name of a built-in scene (``builtin_scenes()``), a Mitsuba-style dict (``load_dict``), or a
``Scene`` loaded before. The image is linear RGB, ``float32``, height x width x 3. With
``layers=`` it also returns the render layers (docs/layers.md) as a dict of arrays.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, Mapping, Optional, Tuple, Union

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
    "LAYERS",
    "read_exr",
    "render",
    "save_image",
]

DICT_SOURCE = "<dict>"

#: The render layers, by the names ``layers=`` and ``caustic render --layers`` take (and
#: ``"all"`` for every one), in the order they are rendered. The first five are the light
#: layers: they sum to the image.
LAYERS = tuple(_native.layer_names())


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
    layers: Optional[Union[str, Iterable[str]]] = None,
) -> Union[Tuple[np.ndarray, dict], Tuple[np.ndarray, dict, Dict[str, np.ndarray]]]:
    """Renders ``scene`` and returns ``(image, stats)``, or ``(image, stats, layers)`` when
    ``layers`` is given.

    ``image`` is the linear RGB image (the mean of the passes), a ``float32`` NumPy array of
    shape (height, width, 3); ``stats`` the counts and timings ``caustic render --json`` prints
    (photons emitted and stored, rays traced, ``times`` in milliseconds) with ``passes``,
    ``stopped``, ``error_estimate`` and ``radius``. ``spp``, ``seed``, ``width``, ``height``
    and ``photons`` override the scene's values; ``passes``, ``time`` (seconds) and ``until``
    (a relative error) are ``caustic render``'s ``--passes``, ``--time`` and ``--until``;
    ``threads`` is the worker count (default: one per core).

    ``layers`` names render layers (``LAYERS``, or ``"all"``), as ``caustic render --layers``
    does; the progressive integrator renders them. They come back as a dict from name to a
    ``float32`` array of shape (height, width, 3), (height, width, 1) for ``depth``, each the
    mean of the passes like the image (``variance`` the variance of the image's mean, from the
    passes' spread). The six light layers (direct, caustic, indirect, specular, emission, volume)
    sum to the image. An unknown name, or layers with another integrator, is a
    ``ValueError`` naming it. Without ``layers`` no layers are rendered, whatever the scene
    file's ``[render] layers`` says (that is for the command line's output file).

    The GIL is released while rendering, so other Python threads run; Ctrl-C raises
    ``KeyboardInterrupt`` at once and cancels the render, which stops at the end of the pass
    in flight.
    """
    loaded = _scene(scene)
    if isinstance(layers, str):
        layers = [layers]
    elif layers is not None:
        layers = list(layers)
        if not all(isinstance(name, str) for name in layers):
            raise TypeError(f"layers must be names (strings), found {layers!r}")
    pixels, h, w, c, stats, layer_bytes = _native.render(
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
        layers=layers,
    )
    image = np.frombuffer(pixels, dtype=np.float32).reshape(h, w, c)
    stats = json.loads(stats)
    stats["scene"] = loaded.source
    if layer_bytes is None:
        return image, stats
    return image, stats, _layer_arrays(layer_bytes, h, w)


def _layer_arrays(layer_bytes, height: int, width: int) -> Dict[str, np.ndarray]:
    """The native layers ``(name, float32 bytes, channels)`` as a dict of H x W x C arrays."""
    return {
        name: np.frombuffer(data, dtype=np.float32).reshape(height, width, channels)
        for name, data, channels in layer_bytes
    }


def save_image(
    image: np.ndarray,
    path: Union[str, os.PathLike],
    exposure: float = 0.0,
    layers: Optional[Mapping[str, np.ndarray]] = None,
) -> None:
    """Writes an H x W x 3 linear image as ``caustic render`` writes its output.

    The extension picks the format: ``.exr`` (OpenEXR) and ``.pfm`` keep the 32-bit float
    values; ``.png`` is 8-bit sRGB after multiplying by ``2**exposure`` and clamping. The file
    is written to a temporary name and renamed into place when complete.

    ``layers`` (a dict as ``render(..., layers=...)`` returns, or any name → H x W x 3,
    H x W x 1 or H x W array) go into the same OpenEXR file beside the image, as the
    channels ``NAME.R``, ``NAME.G``, ``NAME.B`` (``NAME.Y`` for one channel) that
    ``caustic render --layers`` writes; names are ASCII letters, digits and ``_``. Layers
    need an ``.exr`` path.
    """
    array = np.ascontiguousarray(image, dtype=np.float32)
    if array.ndim != 3 or array.shape[2] != 3:
        raise ValueError(f"expected an H x W x 3 image, found shape {array.shape}")
    height, width, _ = array.shape
    native_layers = []
    for name, layer in (layers or {}).items():
        data = np.ascontiguousarray(layer, dtype=np.float32)
        if data.ndim == 2:
            data = data[:, :, np.newaxis]
        if data.ndim != 3 or data.shape[:2] != (height, width) or data.shape[2] not in (1, 3):
            raise ValueError(
                f"layer {name!r}: expected {height} x {width} x 3 or x 1 like the image, "
                f"found shape {data.shape}"
            )
        native_layers.append((str(name), data.tobytes(), data.shape[2]))
    _native.save_image(
        array.tobytes(), height, width, os.fspath(path), float(exposure), native_layers
    )


def read_exr(
    path: Union[str, os.PathLike], layers: bool = False
) -> Union[np.ndarray, Tuple[np.ndarray, Dict[str, np.ndarray]]]:
    """Reads an OpenEXR image's R, G and B channels as an H x W x 3 ``float32`` array.

    With ``layers=True`` returns ``(image, layers)``, ``layers`` the file's render layers (its
    ``NAME.R/.G/.B`` and ``NAME.Y`` channels) as ``render`` returns them.
    """
    if not layers:
        pixels, height, width = _native.read_exr(os.fspath(path))
        return np.frombuffer(pixels, dtype=np.float32).reshape(height, width, 3)
    pixels, height, width, layer_bytes = _native.read_exr_layers(os.fspath(path))
    image = np.frombuffer(pixels, dtype=np.float32).reshape(height, width, 3)
    return image, _layer_arrays(layer_bytes, height, width)
