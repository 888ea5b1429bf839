"""Render layers from Python: ``render(..., layers=)``, and layers in and out of EXR files."""

import subprocess

import numpy as np
import pytest

import caustic

#: The physically based seed scene, rendered by the progressive integrator.
SCENE = "seed-spheres-pbr"
LIGHT = ("direct", "caustic", "indirect", "specular", "emission", "volume")


def small(**kw):
    """Overrides that make the scene quick to render: 3 passes of 48 x 36 pixels."""
    return {**dict(width=48, height=36, passes=3, seed=2), **kw}


@pytest.fixture(scope="module")
def all_layers():
    """One render of every layer, shared by the tests that only look at it."""
    return caustic.render(SCENE, layers="all", **small())


def test_layers_all_gives_every_layer_as_float32_height_by_width_by_channels(all_layers):
    image, stats, layers = all_layers
    assert list(layers) == list(caustic.LAYERS)
    assert len(caustic.LAYERS) == 11 and caustic.LAYERS[:6] == LIGHT
    for name, layer in layers.items():
        assert layer.dtype == np.float32, name
        assert layer.shape == ((36, 48, 1) if name == "depth" else (36, 48, 3)), name
        assert np.isfinite(layer).all(), name
    assert stats["passes"] == 3
    assert all(layer.flags.writeable for layer in layers.values())  # the caller's arrays


def test_the_light_layers_sum_to_the_image_to_float_rounding(all_layers):
    image, _, layers = all_layers
    parts = [layers[name].astype(np.float64) for name in LIGHT]
    total = sum(parts)
    # Each layer and the image are means in double precision rounded to float32 once: the
    # sum of six such roundings is off by at most a few units in the last place of the
    # largest values.
    bound = 4 * np.finfo(np.float32).eps * (sum(np.abs(p) for p in parts) + np.abs(image))
    assert (np.abs(total - image) <= bound + 1e-30).all(), np.abs(total - image).max()
    # Not a sum that holds because all but one layer are black: the seed scene is lit
    # directly, through the glass (its caustic) and by bounced light.
    for name in ("direct", "caustic", "indirect"):
        assert layers[name].max() > 0.0, name
    # The caustic lies on the floor, where the camera sees no glass: not everywhere.
    assert (layers["caustic"].sum(axis=2) == 0.0).any()


def test_asking_for_layers_does_not_change_the_image(all_layers):
    image, _, _ = all_layers
    plain, _ = caustic.render(SCENE, **small())
    assert np.array_equal(image, plain)


def test_the_other_layers_hold_what_they_name(all_layers):
    _, _, layers = all_layers
    depth = layers["depth"][..., 0]
    assert (depth >= 0.0).all() and depth.max() > 0.0
    # A mean of unit normals is at most 1 long; in a single pass, where each pixel has one
    # sample, every normal of a hit is a unit vector and a miss has none.
    assert (np.linalg.norm(layers["normal"], axis=2) <= 1.0 + 1e-5).all()
    _, _, one = caustic.render(SCENE, layers=["normal", "depth"], **small(passes=1))
    length = np.linalg.norm(one["normal"], axis=2)
    hit = one["depth"][..., 0] > 0.0
    assert hit.any() and not hit.all()
    assert np.allclose(length[hit], 1.0, atol=1e-5) and (length[~hit] == 0.0).all()
    albedo = layers["albedo"]
    assert (albedo >= 0.0).all() and (albedo <= 1.0 + 1e-6).all()
    assert (layers["variance"] >= 0.0).all() and layers["variance"].max() > 0.0


def test_some_layers_and_no_layers():
    image, stats, layers = caustic.render(SCENE, layers=["depth", "caustic", "depth"], **small())
    assert list(layers) == ["caustic", "depth"]
    out = caustic.render(SCENE, layers=[], **small())
    assert len(out) == 3 and out[2] == {}
    assert len(caustic.render(SCENE, **small())) == 2


def test_bad_layer_names_and_integrators_are_refused():
    with pytest.raises(ValueError, match="unknown layer `caustics`"):
        caustic.render(SCENE, layers=["caustic", "caustics"], **small())
    with pytest.raises(ValueError, match="only the progressive and vcm integrators render layers"):
        caustic.render("seed-spheres", layers=["albedo"], width=8, height=6)
    with pytest.raises(TypeError):
        caustic.render(SCENE, layers=[3], **small())


def test_the_layers_are_the_command_lines_and_save_image_writes_them_as_it_does(
    tmp_path, all_layers, caustic_binary
):
    image, _, layers = all_layers
    cli = tmp_path / "cli.exr"
    subprocess.run(
        [caustic_binary, "render", SCENE, "--width", "48", "--height", "36",
         "--passes", "3", "--seed", "2", "--layers", "all", "-o", str(cli)],
        check=True, capture_output=True,
    )
    cli_image, cli_layers = caustic.read_exr(cli, layers=True)
    assert np.array_equal(cli_image, image)
    assert sorted(cli_layers) == sorted(layers)
    ours = tmp_path / "py.exr"
    caustic.save_image(image, ours, layers=layers)
    back_image, back = caustic.read_exr(ours, layers=True)
    assert np.array_equal(back_image, image)
    for name in layers:
        assert np.array_equal(cli_layers[name], layers[name]), name
        assert np.array_equal(back[name], layers[name]), name
    # The same channels under the same names: the files hold the same bytes of pixels.
    assert channel_names(ours) == channel_names(cli)
    assert "depth.Y" in channel_names(ours) and "caustic.R" in channel_names(ours)


def channel_names(path):
    """The channel names in an OpenEXR file's header (its `channels` attribute)."""
    data = path.read_bytes()
    start = data.index(b"channels\0chlist\0") + len(b"channels\0chlist\0") + 4
    names = []
    while data[start] != 0:
        end = data.index(b"\0", start)
        names.append(data[start:end].decode())
        start = end + 1 + 16  # pixel type, pLinear and reserved, x and y sampling
    return names


def test_save_image_takes_any_layers_and_refuses_bad_ones(tmp_path):
    image = np.zeros((4, 5, 3), dtype=np.float32)
    mask = np.arange(20, dtype=np.float64).reshape(4, 5)
    tint = np.full((4, 5, 3), 0.25)
    path = tmp_path / "custom.exr"
    caustic.save_image(image, path, layers={"mask": mask, "tint": tint})
    _, back = caustic.read_exr(path, layers=True)
    assert back["mask"].shape == (4, 5, 1) and np.array_equal(back["mask"][..., 0], mask)
    assert np.array_equal(back["tint"], tint.astype(np.float32))
    assert channel_names(path) == ["B", "G", "R", "mask.Y", "tint.B", "tint.G", "tint.R"]
    with pytest.raises(ValueError, match="need an .exr path"):
        caustic.save_image(image, tmp_path / "a.png", layers={"mask": mask})
    assert not (tmp_path / "a.png").exists()
    with pytest.raises(ValueError, match="layer 'mask'"):
        caustic.save_image(image, path, layers={"mask": mask[:3]})
    with pytest.raises(ValueError, match="layer 'two'"):
        caustic.save_image(image, path, layers={"two": np.zeros((4, 5, 2))})
    with pytest.raises(ValueError, match="not a layer name"):
        caustic.save_image(image, path, layers={"a.b": mask})
