//! Mitsuba 0.5/0.6 scenes (Bitterli's "Rendering Resources" are written in them), read as
//! Mitsuba 0.6 meant them (`src/io/scene/mitsuba/legacy/`).
//!
//! `tests/mitsuba_scenes/legacy/v0.6/` holds scenes in the style of Bitterli's library, each
//! written twice: in Mitsuba 0.6's syntax there and in Mitsuba 3's under `v3/`. Each pair must
//! load to the same scene and render the same image — bit for bit where the mapping is exact
//! (the same numbers in both files), with means within 1 % where a 0.6 value is converted
//! (`<srgb>` colours, decoded by hand to six digits in the twin). Then the warnings (one per
//! approximation, at its line) and the errors (exit 2 at the file, line and element of a 0.6
//! plugin or parameter that has no counterpart).

use crate::common::{image, load};
use caustic::color::Rgb;
use caustic::film::Image;
use caustic::io::scene::{LoadError, LoadOptions, SceneError, load_scene_with};
use std::path::{Path, PathBuf};

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba_scenes/legacy")
}

fn mean(image: &Image) -> Rgb {
    image.pixels.iter().copied().sum::<Rgb>() / image.pixels.len() as f32
}

/// The pairs whose mapping is exact: the same scene, the same image to the bit.
const EXACT: &[&str] = &[
    "cbox.xml",
    "coating.xml",
    "envmap.xml",
    "glass_sphere.xml",
    "instances.xml",
    "ldr_blackbody.xml",
    "media.xml",
    "murky.xml",
    "phong.xml",
    "pointcloud.xml",
    "rough_conductor.xml",
    "spot_bump.xml",
    "textured_floor.xml",
];

/// The pairs whose twin gives a converted value to six digits: the means within 1 %.
const CLOSE: &[&str] = &["plastic.xml"];

#[test]
fn every_scene_has_its_mitsuba_3_twin_and_a_test() {
    let names = |dir: &str| -> Vec<String> {
        let mut n: Vec<String> = std::fs::read_dir(folder().join(dir))
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".xml"))
            .collect();
        n.sort();
        n
    };
    let mut tested: Vec<String> = EXACT.iter().chain(CLOSE).map(|s| s.to_string()).collect();
    tested.sort();
    assert_eq!(names("v0.6"), tested);
    assert_eq!(names("v3"), tested);
    assert!(tested.len() >= 10);
}

#[test]
fn each_0_6_scene_renders_bit_for_bit_as_its_mitsuba_3_twin() {
    for name in EXACT {
        let old = load(&folder().join("v0.6").join(name));
        let new = load(&folder().join("v3").join(name));
        assert!(
            old.scene == new.scene,
            "{name}: the 0.6 scene and its Mitsuba 3 twin differ"
        );
        let (a, b) = (image(&old.scene), image(&new.scene));
        assert_eq!((a.width, a.height), (32, 24), "{name}");
        assert!(
            a.pixels.iter().all(|p| p.is_finite()) && mean(&a).max_element() > 0.0,
            "{name}: not a finite, lit image"
        );
        assert!(a.pixels == b.pixels, "{name}: the images differ");
    }
}

#[test]
fn converted_colours_render_within_one_percent_of_the_twin() {
    for name in CLOSE {
        let old = image(&load(&folder().join("v0.6").join(name)).scene);
        let new = image(&load(&folder().join("v3").join(name)).scene);
        let (a, b) = (mean(&old), mean(&new));
        for c in 0..3 {
            let rel = (a[c] / b[c] - 1.0).abs();
            assert!(rel < 0.01, "{name}: channel {c}: {} against {}", a[c], b[c]);
        }
    }
}

/// `(line, text)` of each warning of the 0.6 scene `name`, the version's left out.
fn warnings(name: &str) -> Vec<(usize, String)> {
    load(&folder().join("v0.6").join(name))
        .warnings
        .iter()
        .filter(|w| !w.message.contains("read as Mitsuba 0.6 reads it"))
        .map(|w| (w.line, w.message.clone()))
        .collect()
}

#[track_caller]
fn has(warnings: &[(usize, String)], line: usize, text: &str) {
    assert!(
        warnings.iter().any(|(l, m)| *l == line && m.contains(text)),
        "no warning at line {line} with {text:?} in {warnings:#?}"
    );
}

#[test]
fn each_approximation_is_one_warning_at_its_line() {
    let w = warnings("cbox.xml");
    has(&w, 7, "`strictNormals` is approximated");
    has(
        &w,
        23,
        "an \"ldrfilm\" (8-bit PNG or JPEG) is read as \"hdrfilm\"",
    );
    has(&w, 28, "`gamma` 2.2 is approximated");
    // The sampler's, the film's, its gamma's and strictNormals': nothing else (the
    // sampling weight of the light and the file format are dropped without changing the image).
    assert_eq!(w.len(), 4, "{w:#?}");

    let w = warnings("ldr_blackbody.xml");
    has(
        &w,
        7,
        "`photonCount`, `initialRadius` of <integrator type=\"ppm\">",
    );
    has(&w, 22, "`tonemapMethod` \"reinhard\" is not applied");
    has(&w, 23, "`key`");
    has(&w, 24, "`burn`");
    has(&w, 25, "pass `--exposure 1`");
    // The blackbody is exact: Planck's radiance through the CIE curves, as 0.6 converts it.
    assert!(!w.iter().any(|(l, _)| *l == 53), "{w:#?}");

    let w = warnings("textured_floor.xml");
    has(&w, 16, "the \"ldsampler\" sampler is approximated");
    has(&w, 16, "sample count (4)");
    has(&w, 26, "\"ewa\" filtering");

    let w = warnings("phong.xml");
    has(
        &w,
        29,
        "a \"phong\" BSDF is approximated by a \"blendbsdf\" (weight 0.5)",
    );
    has(
        &w,
        44,
        "a \"roughdiffuse\" (Oren–Nayar) BSDF is approximated",
    );

    let w = warnings("coating.xml");
    has(
        &w,
        36,
        "a \"coating\" over a diffuse base is approximated by Mitsuba's \"plastic\"",
    );
    has(
        &w,
        50,
        "a \"roughcoating\" over a diffuse base is approximated by Mitsuba's \"roughplastic\"",
    );

    let w = warnings("envmap.xml");
    has(&w, 20, "the \"hammersley\" sampler");
    has(&w, 54, "the \"as\" microfacet distribution");

    let w = warnings("instances.xml");
    has(
        &w,
        8,
        "`bidirectional`, `luminanceSamples`, `twoStage`, `pLarge`",
    );
    has(&w, 63, "`maxSmoothAngle` 30 is approximated");

    let w = warnings("spot_bump.xml");
    has(&w, 7, "the \"adaptive\" integrator");

    // An exporter's `gamma` on an hdrfilm, which 0.6 ignores there (with a warning) too.
    let path = scene_file("hdr_gamma.xml", "");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("</film>", "<float name=\"gamma\" value=\"2.2\"/></film>");
    std::fs::write(&path, text).unwrap();
    let w = load(&path).warnings;
    assert!(
        w.iter()
            .any(|w| w.line == 3 && w.message.contains("`gamma` is not read by an hdrfilm")),
        "{w:#?}"
    );

    // Exact mappings say nothing but the sampler's pattern.
    for name in ["media.xml", "rough_conductor.xml", "plastic.xml"] {
        let w = warnings(name);
        assert_eq!(w.len(), 1, "{name}: {w:#?}");
        assert!(w[0].1.contains("sampler is approximated"), "{w:#?}");
    }
}

/// A 0.6 scene around `body` (one sensor and what `body` adds), written to a file of its own.
fn scene_file(name: &str, body: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba_legacy");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let text = format!(
        "<scene version=\"0.6.0\">\n\
         \t<sensor type=\"perspective\">\n\
         \t\t<film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"6\"/></film>\n\
         \t</sensor>\n\
         {body}\n</scene>\n"
    );
    std::fs::write(&path, text).unwrap();
    path
}

#[track_caller]
fn error(name: &str, body: &str) -> SceneError {
    let path = scene_file(name, body);
    match load_scene_with(&path, &LoadOptions::default()) {
        Err(LoadError::Scene(e)) => e,
        Err(other) => panic!("{name}: not a scene error: {other}"),
        Ok(_) => panic!("{name} loaded"),
    }
}

#[test]
fn a_0_6_plugin_or_parameter_without_a_counterpart_is_an_error_at_its_line() {
    // (file, body, line, column, field, text)
    let cases: &[(&str, &str, usize, usize, &str, &str)] = &[
        (
            "sunsky.xml",
            "\t<emitter type=\"sunsky\">\n\t\t<float name=\"turbidity\" value=\"3\"/>\n\t</emitter>",
            5,
            2,
            "scene/emitter",
            "the Mitsuba 0.6 \"sunsky\" emitter",
        ),
        (
            "sun.xml",
            "\t<emitter type=\"sun\"/>",
            5,
            2,
            "scene/emitter",
            "\"sun\" emitter (Preetham sun, Hosek–Wilkie sky) has no counterpart",
        ),
        (
            // 0.6's measured media by name have no counterpart.
            "medium.xml",
            "\t<shape type=\"sphere\">\n\t\t<medium type=\"homogeneous\" name=\"interior\">\n\
             \t\t\t<string name=\"material\" value=\"Ketchup\"/>\n\t\t</medium>\n\t</shape>",
            7,
            4,
            "scene/shape/medium[@name='interior']/string[@name='material']",
            "0.6's measured media by name (`material`) are not in caustic",
        ),
        (
            // A medium of 0.6's default material (no coefficients) is refused where it is
            // defined.
            "medium_top.xml",
            "\t<medium type=\"homogeneous\" id=\"fog\"><float name=\"density\" value=\"2\"/></medium>\n\
             \t<shape type=\"sphere\"><ref name=\"exterior\" id=\"fog\"/></shape>",
            5,
            2,
            "scene/medium[@id='fog']",
            "takes 0.6's default material",
        ),
        (
            "coated_metal.xml",
            "\t<shape type=\"sphere\">\n\t\t<bsdf type=\"coating\">\n\t\t\t<bsdf type=\"conductor\"/>\n\
             \t\t</bsdf>\n\t</shape>",
            7,
            4,
            "scene/shape/bsdf/bsdf",
            "a \"coating\" over <bsdf type=\"conductor\"> has no counterpart",
        ),
        (
            "coating_absorbs.xml",
            "\t<shape type=\"sphere\">\n\t\t<bsdf type=\"coating\">\n\
             \t\t\t<rgb name=\"sigmaA\" value=\"0.2\"/>\n\t\t\t<bsdf type=\"diffuse\"/>\n\
             \t\t</bsdf>\n\t</shape>",
            7,
            4,
            "scene/shape/bsdf/rgb[@name='sigmaA']",
            "`sigmaA` (absorption inside the coating) has no counterpart",
        ),
        (
            "textured_phong.xml",
            "\t<shape type=\"sphere\">\n\t\t<bsdf type=\"phong\">\n\
             \t\t\t<texture type=\"checkerboard\" name=\"diffuseReflectance\"/>\n\
             \t\t</bsdf>\n\t</shape>",
            7,
            4,
            "scene/shape/bsdf/texture[@name='diffuseReflectance']",
            "a textured `diffuseReflectance` of a \"phong\" BSDF",
        ),
        (
            "mixture.xml",
            "\t<bsdf type=\"mixturebsdf\" id=\"m\">\n\
             \t\t<string name=\"weights\" value=\"0.3, 0.5\"/>\n\
             \t\t<bsdf type=\"diffuse\"/>\n\t\t<bsdf type=\"plastic\"/>\n\t</bsdf>",
            6,
            3,
            "scene/bsdf[@id='m']/string[@name='weights']",
            "`weights` summing to 0.8 (not 1)",
        ),
        (
            "ward.xml",
            "\t<shape type=\"sphere\"><bsdf type=\"ward\"/></shape>",
            5,
            23,
            "scene/shape/bsdf",
            "the Mitsuba 0.6 \"ward\" BSDF (the anisotropic Ward model) has no counterpart",
        ),
        (
            "wrap_zero.xml",
            "\t<texture type=\"bitmap\" id=\"t\">\n\
             \t\t<string name=\"filename\" value=\"x.png\"/>\n\
             \t\t<string name=\"wrapMode\" value=\"zero\"/>\n\t</texture>",
            7,
            3,
            "scene/texture[@id='t']/string[@name='wrapMode']",
            "the wrap mode \"zero\"",
        ),
        (
            "wrap_uv.xml",
            "\t<texture type=\"bitmap\" id=\"t\">\n\
             \t\t<string name=\"wrapModeU\" value=\"repeat\"/>\n\
             \t\t<string name=\"wrapModeV\" value=\"clamp\"/>\n\t</texture>",
            7,
            3,
            "scene/texture[@id='t']/string[@name='wrapModeV']",
            "different wrap modes along u and v",
        ),
        (
            "gamma.xml",
            "\t<texture type=\"bitmap\" id=\"t\">\n\
             \t\t<float name=\"gamma\" value=\"3.5\"/>\n\t</texture>",
            6,
            3,
            "scene/texture[@id='t']/float[@name='gamma']",
            "`gamma` 3.5 has no counterpart",
        ),
        (
            "scale_texture.xml",
            "\t<shape type=\"sphere\">\n\t\t<bsdf type=\"diffuse\">\n\
             \t\t\t<texture type=\"scale\" name=\"reflectance\">\n\
             \t\t\t\t<float name=\"scale\" value=\"0.5\"/>\n\
             \t\t\t\t<texture type=\"checkerboard\"/>\n\
             \t\t\t</texture>\n\t\t</bsdf>\n\t</shape>",
            7,
            4,
            "scene/shape/bsdf/texture[@name='reflectance']",
            "a \"scale\" texture inside <bsdf type=\"diffuse\"> has no counterpart",
        ),
        (
            "ao.xml",
            "\t<integrator type=\"ao\"/>",
            5,
            2,
            "scene/integrator",
            "the Mitsuba 0.6 \"ao\" integrator (ambient occlusion)",
        ),
        (
            "hair.xml",
            "\t<shape type=\"hair\"/>",
            5,
            2,
            "scene/shape",
            "the Mitsuba 0.6 \"hair\" shape has no counterpart",
        ),
        (
            "subsurface.xml",
            "\t<subsurface type=\"dipole\"/>",
            5,
            2,
            "scene/subsurface",
            "a Mitsuba 0.6 <subsurface>",
        ),
    ];
    for (name, body, line, column, field, text) in cases {
        let e = error(name, body);
        assert!(
            (e.line, e.column, e.field.as_str()) == (*line, *column, *field)
                && e.message.contains(text),
            "{name}: {}:{}: {}: {}",
            e.line,
            e.column,
            e.field,
            e.message
        );
    }
}

#[test]
fn the_command_line_exits_2_naming_the_file_line_and_element() {
    let path = scene_file("sunsky_cli.xml", "\t<emitter type=\"sunsky\"/>");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(&path)
        .arg("-o")
        .arg(path.with_extension("exr"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("sunsky_cli.xml:5:2") && stderr.contains("scene/emitter"),
        "{stderr}"
    );
}

#[test]
fn the_version_decides_how_a_file_is_read() {
    // In Mitsuba 0.6's RGB build a flat spectrum is grey on an emitter too; Mitsuba 3 makes it
    // the equal-energy white.
    let lights = |name: &str, version: &str, tag: &str, value: &str| {
        let path = scene_file(
            name,
            &format!(
                "\t<emitter type=\"point\"><{tag} name=\"intensity\" value=\"{value}\"/></emitter>"
            ),
        );
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, text.replace("0.6.0", version)).unwrap();
        load(&path).scene.lights
    };
    let grey = lights("grey_3.xml", "3.0.0", "rgb", "2");
    assert_eq!(lights("flat_0.6.xml", "0.6.0", "spectrum", "2"), grey);
    assert_ne!(lights("flat_3.xml", "3.0.0", "spectrum", "2"), grey);
    // A sampled emission spectrum is integrated alike by both (no illuminant).
    let sampled = "400:2, 550:1, 700:3";
    assert_eq!(
        lights("sampled_0.6.xml", "0.6.0", "spectrum", sampled),
        lights("sampled_3.xml", "3.0.0", "spectrum", sampled)
    );
    // A 0.6 plugin in a Mitsuba 3 file is Mitsuba 3's error.
    let path = scene_file("ldrfilm_3.xml", "");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace("0.6.0", "3.0.0").replace("hdrfilm", "ldrfilm");
    std::fs::write(&path, text).unwrap();
    match load_scene_with(&path, &LoadOptions::default()) {
        Err(LoadError::Scene(e)) => assert!(e.message.contains("ldrfilm"), "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Mitsuba 0.6's plugin types by element, to put in each other's place.
const TYPES: &[(&str, &[&str])] = &[
    (
        "integrator",
        &[
            "path",
            "volpath",
            "volpath_simple",
            "direct",
            "bdpt",
            "ptracer",
            "photonmapper",
            "ppm",
            "sppm",
            "pssmlt",
            "mlt",
            "erpt",
            "vpl",
            "adaptive",
            "irrcache",
            "ao",
            "field",
            "multichannel",
        ],
    ),
    (
        "sampler",
        &[
            "independent",
            "stratified",
            "ldsampler",
            "halton",
            "hammersley",
            "sobol",
        ],
    ),
    ("film", &["hdrfilm", "tiledhdrfilm", "ldrfilm", "mfilm"]),
    (
        "bsdf",
        &[
            "diffuse",
            "roughdiffuse",
            "dielectric",
            "roughdielectric",
            "thindielectric",
            "conductor",
            "roughconductor",
            "plastic",
            "coating",
            "phong",
            "ward",
            "mixturebsdf",
            "blendbsdf",
            "mask",
            "twosided",
            "bumpmap",
            "difftrans",
        ],
    ),
    (
        "texture",
        &[
            "bitmap",
            "checkerboard",
            "scale",
            "vertexcolors",
            "gridtexture",
            "wireframe",
        ],
    ),
    (
        "emitter",
        &[
            "point",
            "area",
            "spot",
            "directional",
            "collimated",
            "constant",
            "envmap",
            "sunsky",
            "sun",
            "sky",
        ],
    ),
    (
        "shape",
        &[
            "obj",
            "ply",
            "serialized",
            "sphere",
            "rectangle",
            "disk",
            "cube",
            "cylinder",
            "hair",
            "heightfield",
            "shapegroup",
            "instance",
        ],
    ),
    (
        "sensor",
        &["perspective", "thinlens", "orthographic", "spherical"],
    ),
    ("medium", &["homogeneous", "heterogeneous"]),
];

#[test]
fn no_edit_of_a_0_6_scene_makes_the_reader_panic() {
    // Each scene with one line left out, each plugin replaced by every other of its kind (but
    // the rough plastics, which precompute tables for a second as they are read) and each
    // value by odd ones: the upgrade and the readers may refuse them, never panic.
    let read = |text: &str, path: &Path| {
        let _ = caustic::io::scene::parse_scene_bytes(text.as_bytes().to_vec(), path);
    };
    // Rough plastics precompute their tables as they are read (a second each): left out.
    for name in EXACT
        .iter()
        .filter(|n| !["coating.xml", "pointcloud.xml"].contains(n))
    {
        let path = folder().join("v0.6").join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for skip in 0..lines.len() {
            let edited: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != skip)
                .map(|(_, l)| *l)
                .collect();
            read(&edited.join("\n"), &path);
        }
        for (tag, types) in TYPES {
            let open = format!("<{tag} type=\"");
            for (at, _) in text.match_indices(&open) {
                let start = at + open.len();
                let end = start + text[start..].find('"').unwrap();
                for t in *types {
                    read(&format!("{}{t}{}", &text[..start], &text[end..]), &path);
                }
            }
        }
        for (at, _) in text.match_indices("value=\"") {
            let start = at + "value=\"".len();
            let end = start + text[start..].find('"').unwrap();
            for odd in ["", "-1", "0", "1e39", "#zzzzzz", "#ffffff", "0.5, 2", "x"] {
                read(&format!("{}{odd}{}", &text[..start], &text[end..]), &path);
            }
        }
    }
}
