#!/usr/bin/env python3
"""Write tests/reference/bsdf_values.json: Mitsuba 3's own BSDF values, which tests/bsdf_mitsuba.rs
compares caustic's BSDFs against.

For every case (a Mitsuba plugin with parameters) it records, at a set of direction pairs in the
local shading frame (the identity frame, so directions are given as they are): `bsdf.eval` in
radiance and importance mode and `bsdf.pdf`; and, for delta lobes, `bsdf.sample` at given random
numbers. It also records the RGB values Mitsuba's RGB mode gives every named conductor's η and k,
and some wavelength:value spectra converted as its XML reader converts them.

Conventions: Mitsuba's `si.wi` is caustic's `wo`, Mitsuba's `wo` caustic's `wi`; Mitsuba's eval
includes the cosine |cos θ| of its `wo`, which the JSON keeps (the test divides it out).

Run with the reference virtual environment (no LLVM needed, scalar_rgb):
    ~/.cache/caustic-mitsuba-venv/bin/python tests/reference/bsdf_values.py
"""
import json
import math
import pathlib
import random

import mitsuba as mi

mi.set_variant("scalar_rgb")

HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE / "bsdf_values.json"
DATA = pathlib.Path(mi.__file__).parent / "data" / "ior"

CASES = [
    ("roughconductor_default", {"type": "roughconductor"}),
    ("roughconductor_ggx_au", {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3, "material": "Au"}),
    ("roughconductor_beckmann_aniso_al", {"type": "roughconductor", "alpha_u": 0.05, "alpha_v": 0.3, "material": "Al"}),
    ("roughconductor_ggx_aniso_cu_tinted", {"type": "roughconductor", "distribution": "ggx", "alpha_u": 0.6, "alpha_v": 0.2,
                                            "material": "Cu", "specular_reflectance": {"type": "rgb", "value": [0.8, 0.9, 0.7]}}),
    ("roughconductor_all_normals", {"type": "roughconductor", "distribution": "ggx", "alpha": 0.2, "material": "Ag",
                                    "sample_visible": False}),
    ("roughconductor_eta_k", {"type": "roughconductor", "distribution": "beckmann", "alpha": 0.4,
                              "eta": {"type": "rgb", "value": [0.2, 0.9, 1.1]}, "k": {"type": "rgb", "value": [3.9, 2.4, 2.2]}}),
    ("roughdielectric_default", {"type": "roughdielectric"}),
    ("roughdielectric_ggx_water", {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.3, "int_ior": "water", "ext_ior": 1.0}),
    ("roughdielectric_ggx_aniso", {"type": "roughdielectric", "distribution": "ggx", "alpha_u": 0.1, "alpha_v": 0.4, "int_ior": 1.5, "ext_ior": 1.0}),
    ("roughdielectric_tinted", {"type": "roughdielectric", "distribution": "beckmann", "alpha": 0.2, "int_ior": 1.7, "ext_ior": 1.2,
                                "specular_reflectance": {"type": "rgb", "value": [0.9, 0.8, 0.7]},
                                "specular_transmittance": {"type": "rgb", "value": [0.7, 0.8, 0.9]}}),
    ("roughdielectric_all_normals", {"type": "roughdielectric", "distribution": "beckmann", "alpha": 0.25, "sample_visible": False}),
    ("plastic_default", {"type": "plastic"}),
    ("plastic_nonlinear", {"type": "plastic", "nonlinear": True, "int_ior": 1.6,
                           "diffuse_reflectance": {"type": "rgb", "value": [0.8, 0.2, 0.1]},
                           "specular_reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}}),
    ("roughplastic_default", {"type": "roughplastic"}),
    ("roughplastic_ggx_nonlinear", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.4, "nonlinear": True, "int_ior": 1.9,
                                    "diffuse_reflectance": {"type": "rgb", "value": [0.1, 0.5, 0.9]}}),
    ("roughplastic_beckmann_smooth", {"type": "roughplastic", "distribution": "beckmann", "alpha": 0.02}),
    ("thindielectric_default", {"type": "thindielectric"}),
    ("thindielectric_tinted", {"type": "thindielectric", "int_ior": 1.33,
                               "specular_transmittance": {"type": "rgb", "value": [0.5, 0.7, 0.9]}}),
    ("conductor_au", {"type": "conductor", "material": "Au"}),
    ("principled_default", {"type": "principled"}),
    ("principled_everything", {"type": "principled", "base_color": {"type": "rgb", "value": [1.0, 1.0, 1.0]},
                               "metallic": 0.7, "specular": 0.6, "roughness": 0.2, "spec_tint": 0.4, "anisotropic": 0.5,
                               "sheen": 0.3, "sheen_tint": 0.2, "clearcoat": 0.6, "clearcoat_gloss": 0.3, "spec_trans": 0.4}),
    ("principled_glass", {"type": "principled", "base_color": {"type": "rgb", "value": [0.9, 0.95, 1.0]},
                          "spec_trans": 1.0, "roughness": 0.3, "eta": 1.45}),
    ("principled_flat_coloured", {"type": "principled", "base_color": {"type": "rgb", "value": [0.8, 0.3, 0.1]},
                                  "roughness": 0.8, "flatness": 0.5, "sheen": 0.5, "spec_tint": 0.5}),
    ("principled_metal", {"type": "principled", "base_color": {"type": "rgb", "value": [0.9, 0.6, 0.2]},
                          "metallic": 1.0, "roughness": 0.4, "anisotropic": 0.8}),
    ("blendbsdf", {"type": "blendbsdf", "weight": 0.3,
                   "a": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.2, 0.6, 0.4]}},
                   "b": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.2, "material": "Cu"}}),
    ("mask", {"type": "mask", "opacity": 0.3,
              "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3}}),
    ("twosided_two", {"type": "twosided",
                      "a": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.1, 0.1]}},
                      "b": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3, "material": "Au"}}),
    ("twosided_one", {"type": "twosided", "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2}}),
    # Textured parameters, evaluated at the pair's uv (the file names are relative to this
    # folder; the Rust test reads the scene from here too).
    ("diffuse_bitmap", {"type": "diffuse", "reflectance": {"type": "bitmap", "filename": "textures/rgb8.png"}}),
    ("plastic_bitmap", {"type": "plastic", "diffuse_reflectance": {"type": "bitmap", "filename": "textures/rgb16.png"}}),
    ("roughplastic_bitmap", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3,
                             "diffuse_reflectance": {"type": "bitmap", "filename": "textures/rgb8.png",
                                                     "filter_type": "nearest"}}),
    ("roughconductor_textured_alpha", {"type": "roughconductor", "distribution": "ggx", "material": "Au",
                                       "alpha_u": {"type": "checkerboard", "color0": 0.05, "color1": 0.4},
                                       "alpha_v": {"type": "bitmap", "filename": "textures/grey.exr"}}),
    ("roughdielectric_textured", {"type": "roughdielectric", "distribution": "ggx",
                                  "alpha": {"type": "checkerboard", "color0": 0.1, "color1": 0.3},
                                  "specular_transmittance": {"type": "bitmap", "filename": "textures/rgb.exr"}}),
    ("principled_textured", {"type": "principled",
                             "base_color": {"type": "bitmap", "filename": "textures/rgb8.png"},
                             "roughness": {"type": "checkerboard", "color0": 0.2, "color1": 0.7},
                             "metallic": {"type": "bitmap", "filename": "textures/grey8.png"},
                             "clearcoat": 0.5}),
    ("blendbsdf_textured", {"type": "blendbsdf",
                            "weight": {"type": "checkerboard", "color0": 0.2, "color1": 0.9},
                            "a": {"type": "diffuse"},
                            "b": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.2}}),
    ("mask_textured", {"type": "mask", "opacity": {"type": "bitmap", "filename": "textures/grey8.png"},
                       "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard"}}}),
    # Normal and bump maps (their images are written by this script, below), over smooth,
    # rough, two-sided and transmitting BSDFs, with and without Mitsuba's two switches.
    ("normalmap_diffuse", {"type": "normalmap",
                           "normalmap": {"type": "bitmap", "filename": "textures/normals8.png", "raw": True, "format": "variant"},
                           "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.5, 0.2]}}}),
    ("normalmap_roughconductor_switches_off", {"type": "normalmap", "flip_invalid_normals": False, "use_shadowing_function": False,
                                               "normalmap": {"type": "bitmap", "filename": "textures/normals8.png", "raw": True,
                                                             "format": "variant"},
                                               "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.25, "material": "Au"}}),
    ("normalmap_dielectric", {"type": "normalmap",
                              "normalmap": {"type": "bitmap", "filename": "textures/normals8.png", "raw": True, "format": "variant"},
                              "bsdf": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}}),
    ("normalmap_twosided_plastic", {"type": "normalmap",
                                    "normalmap": {"type": "bitmap", "filename": "textures/normals8.png", "raw": True, "format": "variant"},
                                    "bsdf": {"type": "twosided", "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3}}}),
    ("bumpmap_roughplastic", {"type": "bumpmap", "scale": 0.3,
                              "bumpmap": {"type": "bitmap", "filename": "textures/heights8.png", "raw": True, "format": "variant"},
                              "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2,
                                       "diffuse_reflectance": {"type": "rgb", "value": [0.2, 0.4, 0.7]}}}),
    ("bumpmap_conductor_no_shadowing", {"type": "bumpmap", "scale": 0.08, "use_shadowing_function": False,
                                        "bumpmap": {"type": "bitmap", "filename": "textures/heights8.png", "raw": True, "format": "variant"},
                                        "bsdf": {"type": "conductor", "material": "Cu"}}),
    ("twosided_bumpmap_diffuse", {"type": "twosided",
                                  "bsdf": {"type": "bumpmap", "scale": 0.3,
                                           "bumpmap": {"type": "bitmap", "filename": "textures/grey.exr"},
                                           "bsdf": {"type": "diffuse"}}}),
    # The thin principled (appended last, so that the random numbers of the cases above stay
    # what they were).
    ("principledthin_default", {"type": "principledthin"}),
    ("principledthin_documentation", {"type": "principledthin", "base_color": {"type": "rgb", "value": [0.7, 0.1, 0.1]},
                                      "roughness": 0.15, "spec_tint": 0.1, "anisotropic": 0.5, "spec_trans": 0.8,
                                      "diff_trans": 0.3, "eta": 1.33}),
    ("principledthin_everything", {"type": "principledthin", "base_color": {"type": "rgb", "value": [0.8, 0.6, 0.4]},
                                   "roughness": 0.6, "anisotropic": 0.3, "spec_trans": 0.5, "diff_trans": 1.0,
                                   "sheen": 0.5, "sheen_tint": 0.5, "flatness": 0.5, "spec_tint": 0.3, "eta": 1.6,
                                   "specular_reflectance_sampling_rate": 0.5,
                                   "diffuse_transmittance_sampling_rate": 2.0}),
    ("principledthin_smooth_pane", {"type": "principledthin", "base_color": {"type": "rgb", "value": [0.9, 0.95, 1.0]},
                                    "roughness": 0.1, "spec_trans": 1.0, "eta": 1.5}),
    ("principledthin_textured", {"type": "principledthin",
                                 "base_color": {"type": "bitmap", "filename": "textures/rgb8.png"},
                                 "roughness": {"type": "checkerboard", "color0": 0.2, "color1": 0.7},
                                 "spec_trans": {"type": "bitmap", "filename": "textures/grey8.png"},
                                 "eta": 1.4,
                                 "diff_trans": 0.8}),
]

# The tangents every case is evaluated with: unequal and not orthogonal, so that a bump map's
# use of them is seen (the other BSDFs ignore them).
DP_DU = [0.8, 0.3, 0.0]
DP_DV = [-0.2, 1.1, 0.0]


def write_maps():
    """The normal and height maps of the cases: gentle bumps, as real maps are."""
    import numpy as np
    out = HERE / "textures"
    y, x = np.mgrid[0:8, 0:8] / 8.0
    n = np.stack([0.35 * np.sin(2 * np.pi * x), 0.3 * np.cos(2 * np.pi * (x + y)), np.ones_like(x)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    mi.Bitmap(np.round((n + 1) / 2 * 255).astype(np.uint8)).write(str(out / "normals8.png"))
    y, x = np.mgrid[0:16, 0:16] / 16.0
    h = 0.5 + 0.25 * np.sin(2 * np.pi * x) * np.cos(4 * np.pi * y) + 0.2 * np.sin(2 * np.pi * (x + 2 * y))
    mi.Bitmap(np.round(h * 255).astype(np.uint8)[..., None]).write(str(out / "heights8.png"))


def local_frame_si(wi, uv=(0.5, 0.5)):
    si = mi.SurfaceInteraction3f()
    si.p = mi.Point3f(0, 0, 0)
    si.n = mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(mi.Vector3f(1, 0, 0), mi.Vector3f(0, 1, 0), mi.Vector3f(0, 0, 1))
    si.dp_du = mi.Vector3f(*DP_DU)
    si.dp_dv = mi.Vector3f(*DP_DV)
    si.wi = mi.Vector3f(*wi)
    si.uv = mi.Point2f(*uv)
    return si


def sph(theta_deg, phi_deg):
    t, p = math.radians(theta_deg), math.radians(phi_deg)
    return [math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)]


def num(x):
    """A float kept to 8 significant digits (the JSON stays small; f32 has 7)."""
    return float(f"{float(x):.8g}")


def rgb(c):
    return [num(c[0]), num(c[1]), num(c[2])]


def vec(v):
    return [num(v[0]), num(v[1]), num(v[2])]


def pairs_for(bsdf, rng):
    """Direction pairs: fixed angles, random ones on the sphere, and the BSDF's own samples."""
    ctx = mi.BSDFContext()
    out = []
    for theta_o in [0.0, 30.0, 60.0, 85.0, 130.0]:
        wo = sph(theta_o, 20.0)
        for theta_i, phi_i in [(0.0, 0.0), (30.0, 200.0), (60.0, 260.0), (80.0, 10.0),
                               (120.0, 300.0), (165.0, 45.0)]:
            out.append((wo, sph(theta_i, phi_i)))
        for _ in range(5):
            s, _ = bsdf.sample(ctx, local_frame_si(wo), rng.random(), mi.Point2f(rng.random(), rng.random()))
            w = [float(s.wo[0]), float(s.wo[1]), float(s.wo[2])]
            if abs(w[2]) > 1e-3 and not mi.has_flag(s.sampled_type, mi.BSDFFlags.Delta):
                out.append((wo, w))
    return out


def absolute(spec):
    """The spec with its texture file names made absolute (for Mitsuba, run from anywhere)."""
    out = {}
    for k, v in spec.items():
        if isinstance(v, dict):
            out[k] = absolute(v)
        elif k == "filename":
            out[k] = str(HERE / v)
        else:
            out[k] = v
    return out


def textured(spec):
    return any(isinstance(v, dict) and (v.get("type") in ("bitmap", "checkerboard") or textured(v))
               for v in spec.values())


def case_record(name, spec, rng):
    bsdf = mi.load_dict(absolute(spec))
    vary_uv = textured(spec)
    rad = mi.BSDFContext(mi.TransportMode.Radiance)
    imp = mi.BSDFContext(mi.TransportMode.Importance)
    evals = []
    for wo, wi in pairs_for(bsdf, rng):
        uv = (rng.random(), rng.random()) if vary_uv else (0.5, 0.5)
        si = local_frame_si(wo, uv)
        v = mi.Vector3f(*wi)
        evals.append({
            "wo": vec(wo), "wi": vec(wi), "uv": [num(uv[0]), num(uv[1])],
            "radiance": rgb(bsdf.eval(rad, si, v)),
            "importance": rgb(bsdf.eval(imp, si, v)),
            "pdf": num(bsdf.pdf(rad, si, v)),
        })
    samples = []
    for theta_o in [0.0, 40.0, 75.0, 130.0]:
        wo = sph(theta_o, 35.0)
        for u_lobe in [0.01, 0.05, 0.3, 0.6, 0.95]:
            u = [rng.random(), rng.random()]
            # Textured cases (normal maps over delta BSDFs) are sampled at a varying uv too.
            uv = (rng.random(), rng.random()) if vary_uv and name.startswith(("normalmap", "bumpmap")) else (0.5, 0.5)
            for mode, ctx in [("radiance", rad), ("importance", imp)]:
                s, w = bsdf.sample(ctx, local_frame_si(wo, uv), u_lobe, mi.Point2f(*u))
                if not mi.has_flag(s.sampled_type, mi.BSDFFlags.Delta) or float(s.pdf) == 0.0:
                    continue
                samples.append({
                    "wo": vec(wo), "u_lobe": u_lobe, "mode": mode, "uv": [num(uv[0]), num(uv[1])],
                    "wi": vec(s.wo),
                    "weight": rgb(w), "pdf": num(s.pdf),
                    "null": bool(mi.has_flag(s.sampled_type, mi.BSDFFlags.Null)),
                })
    return {"name": name, "spec": spec, "evals": evals, "samples": samples}


def named_conductors():
    names = sorted({p.name.split(".")[0] for p in DATA.glob("*.eta.spd")})
    out = {}
    for n in names:
        if not (DATA / f"{n}.k.spd").exists():
            continue
        params = mi.traverse(mi.load_dict({"type": "conductor", "material": n}))
        out[n] = {"eta": rgb(params["eta.value"]), "k": rgb(params["k.value"])}
    return out


def spectra():
    lists = [
        [(400.0, 0.5), (500.0, 0.8), (600.0, 0.2), (700.0, 0.1)],
        [(380.0, 0.05), (450.0, 0.9), (520.0, 0.3), (610.0, 0.6), (780.0, 0.4)],
        [(300.0, 1.5), (550.0, 2.8), (830.0, 0.2)],
    ]
    out = []
    for pairs in lists:
        w = [p[0] for p in pairs]
        v = [p[1] for p in pairs]
        text = ", ".join(f"{a:g}:{b:g}" for a, b in pairs)
        refl = mi.load_string(f'<bsdf version="3.0.0" type="diffuse"><spectrum name="reflectance" value="{text}"/></bsdf>')
        eta = mi.load_string(f'<bsdf version="3.0.0" type="roughconductor"><spectrum name="eta" value="{text}"/></bsdf>')
        emit = mi.load_string(f'<emitter version="3.0.0" type="point"><spectrum name="intensity" value="{text}"/></emitter>')
        out.append({
            "value": text,
            "wavelengths": w, "values": v,
            "reflectance": rgb(mi.traverse(refl)["reflectance.value"]),
            "unbounded": rgb(mi.traverse(eta)["eta.value"]),
            "emission": rgb(mi.traverse(emit)["intensity.value"]),
        })
    uniform = mi.load_string('<emitter version="3.0.0" type="point"><spectrum name="intensity" value="3"/></emitter>')
    return {"lists": out, "uniform_emission_3": rgb(mi.traverse(uniform)["intensity.value"])}


def main():
    write_maps()
    rng = random.Random(20261216)
    data = {
        "about": __doc__.strip().splitlines()[0],
        "mitsuba": mi.__version__,
        "variant": mi.variant(),
        "surface": {"dp_du": DP_DU, "dp_dv": DP_DV},
        "cases": [case_record(name, spec, rng) for name, spec in CASES],
        "named_conductors": named_conductors(),
        "spectra": spectra(),
    }
    OUT.write_text(json.dumps(data, separators=(",", ":")) + "\n")
    print(f"wrote {OUT}: {len(data['cases'])} cases, {len(data['named_conductors'])} named conductors")


if __name__ == "__main__":
    main()
