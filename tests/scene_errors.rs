//! Every class of bad scene input is reported with the file, the line and column, and the
//! dotted path of the field it is about.
//!
//! The scenes are written out in full, one field a line, so that the expected positions can be
//! read off the text.

use caustic::io::scene::toml::parse;
use caustic::io::scene::{LoadError, SceneError, load_scene};
use std::path::{Path, PathBuf};

const FILE: &str = "scenes/bad.toml";

/// A camera that is valid, taking lines 1 to 3.
const CAMERA: &str = "\
[camera]
position = [0.0, 0.0, 10.0]
look_at = [0.0, 0.0, 0.0]
";

/// The error `text` gives, after checking that it names [`FILE`].
fn error(text: &str) -> SceneError {
    let e = parse(text, Path::new(FILE)).expect_err("the scene should be rejected");
    assert_eq!(e.file, PathBuf::from(FILE), "{e}");
    e
}

/// A scene with a glass sphere centred at the origin whose entry ends with the lines `rest`
/// (at line 11 on).
fn glass_sphere(rest: &str) -> String {
    scene(&format!(
        "{GLASS}[[shapes]]\ntype = \"sphere\"\nmaterial = \"glass\"\ncenter = [0.0, 0.0, 0.0]\n{rest}"
    ))
}

/// Checks that `e` is at `line`:`column` about `field`, and that its message contains `words`.
#[track_caller]
fn assert_error(e: &SceneError, line: usize, column: usize, field: &str, words: &str) {
    // Shown with `--nocapture`, to read the messages as a user would.
    eprintln!("{e}");
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (line, column, field),
        "wrong place in: {e}"
    );
    assert!(e.message.contains(words), "`{words}` not in: {e}");
    // The displayed form is what users see and what editors link.
    assert!(
        e.to_string()
            .starts_with(&format!("{FILE}:{line}:{column}: {field}: ")),
        "{e}"
    );
}

/// `CAMERA` followed by `rest`.
fn scene(rest: &str) -> String {
    format!("{CAMERA}{rest}")
}

const GLASS: &str = "\
[materials.glass]
transparency = 0.9
refractive_index = 1.5
";

#[test]
fn the_minimal_scene_is_valid_and_needs_no_lights_or_shapes() {
    let s = parse(CAMERA, Path::new(FILE)).unwrap();
    assert!(s.lights.is_empty() && s.objects.is_empty());
    assert_eq!((s.camera.width, s.camera.height), (640, 480));
    // No photons at all is allowed too: it turns the caustic off.
    parse(&scene("[render]\nphotons = 0\n"), Path::new(FILE)).unwrap();
}

#[test]
fn every_shipped_scene_is_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
            // And each is built into the binary, under its file name.
            let name = path.file_stem().unwrap().to_str().unwrap();
            assert!(
                caustic::scenes::find(name).is_some(),
                "{name} is not a built-in scene"
            );
            count += 1;
        }
    }
    assert!(count > 0);
}

#[test]
fn missing_field_is_reported_at_the_table_that_lacks_it() {
    let e = error(&glass_sphere(""));
    assert_error(&e, 7, 1, "shapes[0].radius", "missing field `radius`");

    let e = error("[camera]\nposition = [0.0, 0.0, 10.0]\n");
    assert_error(&e, 1, 1, "camera.look_at", "missing field `look_at`");

    let e = error("[render]\nphotons = 10\n");
    assert_error(&e, 1, 1, "camera", "missing field `camera`");
}

#[test]
fn missing_field_of_an_inline_table_is_reported_at_its_brace() {
    let e = error(&format!(
        "lights = [{{ type = \"point\", position = [0, 5, 0] }}]\n{CAMERA}"
    ));
    assert_error(&e, 1, 11, "lights[0].energy", "missing field `energy`");
}

#[test]
fn unknown_field_at_the_top_level() {
    let e = error(&scene("[rendr]\nphotons = 5\n"));
    assert_error(
        &e,
        4,
        2,
        "rendr",
        "unknown field `rendr` (did you mean `render`?)",
    );
}

#[test]
fn unknown_field_in_the_camera() {
    let e = error(&scene("fovy = 40.0\n"));
    assert_error(&e, 4, 1, "camera.fovy", "unknown field `fovy`");
    assert!(e.message.contains("`fov`"), "lists the valid fields: {e}");
}

#[test]
fn unknown_field_in_a_shape() {
    let e = error(&glass_sphere("radus = 1.0\n"));
    assert_error(&e, 11, 1, "shapes[0].radus", "did you mean `radius`?");
}

#[test]
fn unknown_field_in_a_transform() {
    let e = error(&scene(&format!(
        "{GLASS}\
[[shapes]]
type = \"box\"
material = \"glass\"
transform = {{ translate = [0, 1, 0], rotation = [0, 45, 0] }}
"
    )));
    assert_error(
        &e,
        10,
        38,
        "shapes[0].transform.rotation",
        "did you mean `rotate`?",
    );
}

#[test]
fn map_scale_is_only_for_planes() {
    let e = error(&glass_sphere("radius = 1.0\nmap_scale = 0.5\n"));
    assert_error(&e, 12, 1, "shapes[0].map_scale", "only planes");
}

#[test]
fn unknown_field_in_a_material() {
    let e = error(&scene("[materials.glass]\nior = 1.5\n"));
    assert_error(
        &e,
        5,
        1,
        "materials.glass.ior",
        "did you mean `refractive_index`?",
    );
}

#[test]
fn unknown_field_in_a_light() {
    let e = error(&scene(
        "[[lights]]\ntype = \"point\"\nposition = [0.0, 5.0, 0.0]\nenergy = 1.0\nradius = 2.0\n",
    ));
    assert_error(&e, 8, 1, "lights[0].radius", "unknown field `radius`");
}

#[test]
fn wrong_type_is_reported_at_the_value() {
    let e = error(&glass_sphere("radius = \"big\"\n"));
    assert_error(
        &e,
        11,
        10,
        "shapes[0].radius",
        "expected a number, found the string \"big\"",
    );

    let e = error(&scene("width = 640.0\n"));
    assert_error(&e, 4, 9, "camera.width", "without a decimal point");

    let e = error(&scene("up = [0.0, 1.0]\n"));
    assert_error(&e, 4, 6, "camera.up", "an array of 3 numbers");

    let e = error(&scene("up = [0.0, true, 0.0]\n"));
    assert_error(&e, 4, 12, "camera.up[1]", "found the boolean true");

    let e = error(&scene("[shapes]\ntype = \"sphere\"\n"));
    assert_error(&e, 4, 1, "shapes", "[[shapes]], with double brackets");
}

#[test]
fn negative_radius() {
    let e = error(&glass_sphere("radius = -1.0\n"));
    assert_error(
        &e,
        11,
        10,
        "shapes[0].radius",
        "must be greater than 0, found -1",
    );
}

#[test]
fn refractive_index_below_one() {
    let e = error(&scene("[materials.glass]\nrefractive_index = 0.8\n"));
    assert_error(
        &e,
        5,
        20,
        "materials.glass.refractive_index",
        "must be at least 1",
    );
}

#[test]
fn look_at_equal_to_position() {
    let e = error("[camera]\nposition = [1.0, 2.0, 3.0]\nlook_at = [1.0, 2.0, 3.0]\n");
    assert_error(&e, 3, 11, "camera.look_at", "must differ from `position`");
}

#[test]
fn up_parallel_to_the_view_even_by_default() {
    let e = error("[camera]\nposition = [0.0, 10.0, 0.0]\nlook_at = [0.0, 0.0, 0.0]\n");
    assert_error(&e, 1, 1, "camera.up", "the default up is [0, 1, 0]");
}

#[test]
fn not_toml_at_all() {
    let e = error("this is not a scene\n");
    assert_error(&e, 1, 6, "-", "not valid TOML");
}

#[test]
fn not_text_at_all() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scene_errors-binary");
    std::fs::create_dir_all(&dir).unwrap();
    let path = crate::support::write_in(&dir, "image.toml", b"# ok\n\x89PNG\r\n");
    let Err(LoadError::Scene(e)) = load_scene(&path) else {
        panic!("a binary file should be a scene error");
    };
    assert_eq!(
        (e.file.as_path(), e.line, e.column, e.field.as_str()),
        (path.as_path(), 2, 1, "-")
    );
    assert!(e.message.contains("not a text file"), "{e}");
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let e = load_scene(Path::new("scenes/no-such-scene.toml")).unwrap_err();
    assert!(matches!(e, LoadError::Io { .. }), "{e}");
    assert!(e.to_string().contains("no-such-scene.toml"), "{e}");
}

#[test]
fn unknown_shape_type_lists_the_valid_ones() {
    let e = error(&scene(
        "[[shapes]]\ntype = \"sphre\"\nmaterial = \"glass\"\n",
    ));
    assert_error(&e, 5, 8, "shapes[0].type", "did you mean \"sphere\"?");
    assert!(
        e.message
            .contains("\"sphere\", \"plane\", \"box\", \"cylinder\", \"cone\""),
        "{e}"
    );
}

#[test]
fn unknown_material_points_at_the_reference() {
    let e = error(&scene(&format!(
        "{GLASS}\
[[shapes]]
type = \"sphere\"
material = \"glas\"
center = [0.0, 0.0, 0.0]
radius = 1.0
"
    )));
    assert_error(
        &e,
        9,
        12,
        "shapes[0].material",
        "no material named \"glas\"",
    );
    assert!(e.message.contains("did you mean \"glass\"?"), "{e}");
}

#[test]
fn nan_and_infinity_are_rejected() {
    let e = error(&scene("fov = nan\n"));
    assert_error(
        &e,
        4,
        7,
        "camera.fov",
        "expected a finite number, found nan",
    );

    let e = error("[camera]\nposition = [0.0, -inf, 10.0]\nlook_at = [0.0, 0.0, 0.0]\n");
    assert_error(&e, 2, 18, "camera.position[1]", "found -inf");

    // Finite in TOML, but not in the 32-bit floats the renderer uses.
    let e = error(&scene("[render]\ncaustic_scale = 1e300\n"));
    assert_error(&e, 5, 17, "render.caustic_scale", "too large");
}

#[test]
fn ranges_are_checked() {
    let cases: &[(&str, usize, usize, &str, &str)] = &[
        ("fov = 180.0\n", 4, 7, "camera.fov", "between 0 and 180"),
        ("width = 0\n", 4, 9, "camera.width", "between 1 and 16_384"),
        ("height = 100000\n", 4, 10, "camera.height", "found 100_000"),
        (
            "samples_per_pixel = -1\n",
            4,
            21,
            "camera.samples_per_pixel",
            "found -1",
        ),
        (
            "background = [0.1, -0.2, 0.3]\n",
            4,
            20,
            "camera.background[1]",
            "not negative",
        ),
        ("up = [0.0, 0.0, 0.0]\n", 4, 6, "camera.up", "non-zero"),
        (
            "[render]\ngather_count = 0\n",
            5,
            16,
            "render.gather_count",
            "between 1 and",
        ),
        (
            "[render]\nphotons = 10_000_000_000\n",
            5,
            11,
            "render.photons",
            "4_294_967_295",
        ),
        (
            "[render]\ngather_radius = 0.0\n",
            5,
            17,
            "render.gather_radius",
            "greater than 0",
        ),
        (
            "[render]\ncaustic_scale = -1\n",
            5,
            17,
            "render.caustic_scale",
            "at least 0",
        ),
        (
            "[render]\nmax_depth = 65\n",
            5,
            13,
            "render.max_depth",
            "between 0 and 64",
        ),
        (
            "[render]\nmax_depth = 0\n",
            5,
            13,
            "render.max_depth",
            "needs a physically based integrator",
        ),
        (
            "[render]\ncaustic_lookup = \"kdtree\"\n",
            5,
            18,
            "render.caustic_lookup",
            "did you mean \"kd-tree\"?",
        ),
        ("[render]\nseed = -3\n", 5, 8, "render.seed", "found -3"),
        (
            "[materials.m]\ndiffuse = 1.5\n",
            5,
            11,
            "materials.m.diffuse",
            "between 0 and 1",
        ),
        (
            "[materials.m]\nreflectivity = 0.5\ntransparency = 0.6\n",
            6,
            16,
            "materials.m.transparency",
            "at most 1",
        ),
        (
            "[materials.m]\nspecular_exponent = -2\n",
            5,
            21,
            "materials.m.specular_exponent",
            "at least 0",
        ),
        (
            "[[lights]]\ntype = \"point\"\nposition = [0, 5, 0]\nenergy = -1\n",
            7,
            10,
            "lights[0].energy",
            "at least 0",
        ),
        (
            "[[lights]]\ntype = \"sun\"\n",
            5,
            8,
            "lights[0].type",
            "expected one of \"point\", \"spot\"",
        ),
        (
            "[[lights]]\nposition = [0, 5, 0]\n",
            4,
            1,
            "lights[0].type",
            "missing field `type`",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"plane\"\nmaterial = \"m\"\nnormal = [0, 0, 0]\n",
            8,
            10,
            "shapes[0].normal",
            "non-zero",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"plane\"\nmaterial = \"m\"\nmap_scale = 0\n",
            8,
            13,
            "shapes[0].map_scale",
            "greater than 0",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"box\"\nmaterial = \"m\"\nsize = [1, 0, 1]\n",
            8,
            12,
            "shapes[0].size[1]",
            "greater than 0",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"cone\"\nmaterial = \"m\"\nheight = 0\n",
            8,
            10,
            "shapes[0].height",
            "greater than 0",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"cylinder\"\nmaterial = \"m\"\ntransform.scale = [1, 1, 0]\n",
            8,
            26,
            "shapes[0].transform.scale[2]",
            "non-zero",
        ),
        (
            "[materials.m]\n[[shapes]]\ntype = \"cylinder\"\nmaterial = \"m\"\ntransform.rotate = [0, nan, 0]\n",
            8,
            24,
            "shapes[0].transform.rotate[1]",
            "finite",
        ),
        (
            "[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n",
            6,
            12,
            "shapes[0].material",
            "the scene has no [materials]",
        ),
        (
            "[[shapes]]\ntype = \"sphere\"\n",
            4,
            1,
            "shapes[0].material",
            "missing field `material`",
        ),
    ];
    for &(rest, line, column, field, words) in cases {
        let e = error(&scene(rest));
        assert_error(&e, line, column, field, words);
    }
}

#[test]
fn the_documented_example_is_valid() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scene-format.md"))
            .unwrap();
    let start = doc.find("```toml\n").expect("the example") + "```toml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let s = parse(&doc[start..end], Path::new("docs/scene-format.md"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (s.lights.len(), s.materials.len(), s.objects.len()),
        (1, 2, 2)
    );
}

#[test]
fn a_transform_may_be_a_sub_table_of_its_shape() {
    let text = scene(
        "[materials.m]\n[[shapes]]\ntype = \"box\"\nmaterial = \"m\"\n[shapes.transform]\nscale = [1, 0, 1]\n",
    );
    assert_error(
        &error(&text),
        9,
        13,
        "shapes[0].transform.scale[1]",
        "non-zero",
    );
}

#[test]
fn render_layers_are_read_by_name_and_refused_at_the_element_or_field() {
    use caustic::film::LayerKind;
    let layers = |rest: &str| {
        parse(&scene(rest), Path::new(FILE))
            .unwrap_or_else(|e| panic!("{e}"))
            .settings
            .layers
    };
    let progressive = "[render]\nintegrator = \"progressive\"\n";
    assert_eq!(
        layers(&format!("{progressive}layers = [\"depth\", \"caustic\"]\n")),
        [LayerKind::Caustic, LayerKind::Depth]
    );
    assert_eq!(
        layers(&format!("{progressive}layers = \"all\"\n")),
        LayerKind::ALL
    );
    assert_eq!(
        layers(&format!("{progressive}layers = [\"albedo\", \"all\"]\n")),
        LayerKind::ALL
    );
    assert!(layers(progressive).is_empty());
    assert!(layers(&format!("{progressive}layers = []\n")).is_empty());

    // Lines 4 and 5 are `[render]` and the integrator; `layers` is on line 6.
    let e = error(&scene(&format!(
        "{progressive}layers = [\"caustic\", \"caustics\"]\n"
    )));
    assert_error(
        &e,
        6,
        22,
        "render.layers[1]",
        "unknown layer \"caustics\" (did you mean \"caustic\"?)",
    );
    let e = error(&scene(&format!("{progressive}layers = [\"albedo\", 3]\n")));
    assert_error(
        &e,
        6,
        21,
        "render.layers[1]",
        "expected a layer's name, found the integer 3",
    );
    let e = error(&scene(&format!("{progressive}layers = true\n")));
    assert_error(
        &e,
        6,
        10,
        "render.layers",
        "expected an array of layer names",
    );
    let e = error(&scene("[render]\nlayers = [\"albedo\"]\n"));
    assert_error(
        &e,
        5,
        10,
        "render.layers",
        "only the progressive and vcm integrators render layers",
    );
}
