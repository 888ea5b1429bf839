"""The caustic Python package: rendering to NumPy, scene dicts, errors, the GIL and Ctrl-C."""

import math
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import caustic
from caustic import ScalarTransform4f as T

ROOT = pathlib.Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "tests" / "reference"


def small(**kw):
    """Overrides that make any scene quick to render."""
    return dict(width=64, height=48, photons=20_000, **kw)


def test_render_gives_a_float32_height_by_width_by_3_array_and_stats():
    image, stats = caustic.render("seed-spheres", seed=3, **small())
    assert image.dtype == np.float32
    assert image.shape == (48, 64, 3)
    assert np.isfinite(image).all()
    assert image.max() > 0.0
    assert stats["width"] == 64 and stats["height"] == 48
    assert stats["photons_emitted"] == 20_000
    assert 0 < stats["photons_stored"] <= 20_000
    assert stats["scene"] == "seed-spheres"
    assert set(stats["times"]) >= {"photon_tracing_ms", "camera_pass_ms", "total_ms"}
    image[0, 0] = 1.0  # the array is the caller's: writable


def test_a_path_a_scene_and_a_thread_count_render_the_same_image():
    path = ROOT / "scenes" / "seed-spheres.toml"
    a, _ = caustic.render(path, threads=1, **small())
    b, _ = caustic.render(caustic.load_file(str(path)), threads=2, **small())
    assert np.array_equal(a, b)
    c, _ = caustic.render(path, seed=99, **small())
    assert not np.array_equal(a, c)


def test_the_package_renders_and_writes_what_the_command_line_does(tmp_path, caustic_binary):
    exe = caustic_binary
    cli = tmp_path / "cli.exr"
    subprocess.run(
        [exe, "render", "seed-spheres", "--width", "64", "--height", "48",
         "--photons", "20000", "--seed", "5", "-o", str(cli)],
        check=True, capture_output=True,
    )
    image, _ = caustic.render("seed-spheres", seed=5, **small())
    assert np.array_equal(caustic.read_exr(cli), image)
    ours = tmp_path / "py.exr"
    caustic.save_image(image, ours)
    assert np.array_equal(caustic.read_exr(ours), image)


def test_passes_time_and_until_run_the_pass_loop():
    one, s1 = caustic.render("seed-spheres", passes=1, **small())
    three, s3 = caustic.render("seed-spheres", passes=3, **small())
    assert (s1["passes"], s3["passes"]) == (1, 3)
    assert s3["stopped"] == "completed"
    assert s1["error_estimate"] is None and s3["error_estimate"] > 0.0
    # Pass 0 is the plain render; the mean of three passes is another image.
    plain, _ = caustic.render("seed-spheres", **small())
    assert np.array_equal(one, plain) and not np.array_equal(three, plain)
    _, st = caustic.render("seed-spheres", time=0.001, **small())
    assert st["stopped"] == "time" and st["passes"] >= 1
    with pytest.raises(ValueError):
        caustic.render("seed-spheres", time=-1.0)
    with pytest.raises(ValueError):
        caustic.render("seed-spheres", passes=0)


def test_save_image_picks_the_format_by_extension(tmp_path):
    image = np.zeros((4, 5, 3), dtype=np.float32)
    image[..., 1] = 0.5
    caustic.save_image(image, tmp_path / "a.png")
    caustic.save_image(image, tmp_path / "a.exr")
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "a.exr").read_bytes()[:4] == bytes([0x76, 0x2F, 0x31, 0x01])
    with pytest.raises(ValueError):
        caustic.save_image(np.zeros((4, 5)), tmp_path / "b.exr")
    with pytest.raises(OSError):
        caustic.save_image(image, tmp_path / "a.bmp")


def glass_sphere_dict():
    """tests/reference/glass_sphere.xml, written as a Mitsuba 3 scene dict."""
    return {
        "type": "scene",
        "integrator": {"type": "ptracer", "max_depth": 16},
        "sensor": {
            "type": "perspective",
            "fov": 50.0,
            "fov_axis": "x",
            "to_world": T.look_at(origin=[1.0, 3.6, 4.6], target=[-0.7, 0.4, 0], up=[0, 1, 0]),
            "sampler": {"type": "independent", "sample_count": 64},
            "film": {"type": "hdrfilm", "width": 320, "height": 240,
                     "rfilter": {"type": "box"}},
        },
        "light": {"type": "point", "position": [1.5, 4.5, 0],
                  "intensity": {"type": "rgb", "value": [30, 30, 30]}},
        "floor_white": {"type": "diffuse",
                        "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}},
        "glass": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0},
        "floor": {
            "type": "rectangle",
            "to_world": T().scale(20).rotate([1, 0, 0], -90),
            "bsdf": {"type": "ref", "id": "floor_white"},
        },
        "ball": {"type": "sphere", "center": [0, 1.9, 0], "radius": 1.0,
                 "bsdf": {"type": "ref", "id": "glass"}},
    }


def test_a_dict_means_what_the_same_scene_as_xml_means():
    d = caustic.load_dict(glass_sphere_dict())
    x = caustic.load_file(REFERENCE / "glass_sphere.xml")
    assert (d.width, d.height, d.spp) == (320, 240, 64)
    assert (d.width, d.height, d.spp, d.integrator) == (x.width, x.height, x.spp, x.integrator)
    opts = dict(width=80, height=60, spp=4, photons=50_000, seed=1)
    a, sa = caustic.render(d, **opts)
    b, sb = caustic.render(x, **opts)
    assert sa["photons_stored"] == sb["photons_stored"]
    # The camera's matrix is computed in double precision here and in single precision by the
    # XML reader's <lookat>: the images agree to float rounding, not bit for bit.
    assert np.abs(a - b).mean() <= 1e-4 * np.abs(b).mean() + 1e-7


def test_dict_xml_is_mitsubas_form():
    xml = caustic.dict_to_xml(glass_sphere_dict())
    assert xml.startswith('<scene version="3.0.0">')
    assert '<emitter type="point" id="light">' in xml
    assert '<ref name="bsdf" id="glass"/>' in xml
    assert '<integer name="sample_count" value="64"/>' in xml
    assert '<rgb name="reflectance" value="0.5, 0.5, 0.5"/>' in xml


def test_transforms_compose_as_mitsubas():
    m = T().translate([1, 2, 3]).scale(2).matrix
    # Scale first, then translate: the point (1, 1, 1) goes to (3, 4, 5).
    p = [sum(m[i][j] * v for j, v in enumerate([1, 1, 1, 1])) for i in range(3)]
    assert p == [3.0, 4.0, 5.0]
    assert (T.translate([1, 2, 3]) @ T.scale(2)).matrix == m
    r = T.rotate([0, 0, 1], 90).matrix
    assert math.isclose(r[1][0], 1.0) and math.isclose(r[0][1], -1.0)
    cam = T.look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0]).matrix
    # Looks along +z of its frame: down -z of the world, from (0, 0, 5).
    assert [cam[i][2] for i in range(3)] == [0.0, 0.0, -1.0]
    assert [cam[i][3] for i in range(3)] == [0.0, 0.0, 5.0]
    assert [cam[i][1] for i in range(3)] == [0.0, 1.0, 0.0]


def test_a_bad_value_in_a_dict_names_its_key():
    d = glass_sphere_dict()
    d["ball"]["radius"] = -1.0
    with pytest.raises(caustic.SceneError) as e:
        caustic.load_dict(d)
    err = e.value
    assert err.file == "<dict>"
    assert err.field == "ball.radius"
    assert err.line > 0 and err.column > 0
    assert "radius" in str(err) and "-1" in err.message
    # line and column point into the XML the dict stands for.
    line = caustic.dict_to_xml(d).splitlines()[err.line - 1]
    assert 'name="radius"' in line


def test_an_unknown_plugin_in_a_dict_is_a_scene_error():
    d = glass_sphere_dict()
    d["ball"]["type"] = "spheer"
    with pytest.raises(caustic.SceneError) as e:
        caustic.load_dict(d)
    assert e.value.field == "ball.type"
    d = glass_sphere_dict()
    d["light"] = {"type": "sunsky"}
    with pytest.raises(caustic.SceneError) as e:
        caustic.load_dict(d)
    assert e.value.field.startswith("light")
    assert "sunsky" in e.value.message


def test_a_bad_scene_file_raises_scene_error_with_its_location(tmp_path):
    bad = tmp_path / "broken.toml"
    bad.write_text(textwrap.dedent("""\
        [camera]
        position = [0.0, 2.0, 8.0]
        look_at = [0.0, 0.0, 0.0]

        [materials.m]
        diffuse = 0.8

        [[shapes]]
        type = "sphere"
        material = "m"
        center = [0.0, 0.0, 0.0]
        radius = -4.0
        """))
    with pytest.raises(caustic.SceneError) as e:
        caustic.render(bad)
    err = e.value
    assert isinstance(err, ValueError)
    assert pathlib.Path(err.file) == bad
    assert (err.line, err.field) == (12, "shapes[0].radius")
    assert err.column >= 1
    assert "must be greater than 0" in err.message


def test_bad_arguments_are_refused():
    with pytest.raises(FileNotFoundError):
        caustic.render("no-such-scene.toml")
    with pytest.raises(FileNotFoundError):
        caustic.render("no-such-builtin")
    with pytest.raises(ValueError):
        caustic.render("seed-spheres", spp=0)
    with pytest.raises(ValueError):
        caustic.render("seed-spheres", threads=0)
    with pytest.raises(ValueError):
        caustic.render("seed-spheres", width=100_000)
    with pytest.raises(TypeError):
        caustic.render(42)
    with pytest.raises(caustic.SceneError):
        caustic.load_dict({"type": "not-a-scene"})


def test_builtin_scenes_are_listed():
    names = [name for name, _ in caustic.builtin_scenes()]
    assert "seed-spheres" in names and "seed-spheres-pbr" in names


def test_the_gil_is_released_while_rendering():
    done = threading.Event()
    result = {}

    def work():
        result["image"], _ = caustic.render("seed-spheres", width=320, height=240,
                                            photons=200_000, spp=4, threads=1)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    ticks, longest, last = 0, 0.0, time.perf_counter()
    while not done.is_set():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert "image" in result
    # This thread ran all along: no stall near the render's length.
    assert elapsed > 0.2, "the render was too quick to tell"
    assert longest < max(0.5 * elapsed, 0.1), (longest, elapsed)
    assert ticks > 10


def test_ctrl_c_interrupts_a_render():
    script = textwrap.dedent("""\
        import os, signal, threading, time, caustic
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        start = time.perf_counter()
        try:
            caustic.render("seed-spheres", width=1280, height=960, spp=64, threads=1)
            print("finished")
        except KeyboardInterrupt:
            print(f"interrupted {time.perf_counter() - start:.3f}")
        """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    word, seconds = out.stdout.split()
    assert word == "interrupted"
    assert float(seconds) < 2.0
