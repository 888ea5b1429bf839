//! The command line on bad input: exit code 2, a message naming the file, line, column and
//! field, and no output image left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test, under cargo's scratch directory for tests.
fn scratch(name: &str) -> PathBuf {
    crate::support::fresh_dir(&format!("cli_errors-{name}"))
}

/// [`scratch`] holding `contents` as the file `file`: the folder and the file's path.
fn scratch_with(name: &str, file: &str, contents: impl AsRef<[u8]>) -> (PathBuf, PathBuf) {
    crate::support::fresh_dir_with(&format!("cli_errors-{name}"), file, contents)
}

/// Runs `caustic render SCENE -o OUTPUT` plus `extra`.
fn render(scene: &Path, output: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(output)
        .args(extra)
        .output()
        .expect("the binary runs")
}

/// Checks that `out` is a failure on bad input whose message contains every one of `words`,
/// and that `output` was not written.
#[track_caller]
fn assert_rejected(out: &Output, output: &Path, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    for w in words {
        assert!(stderr.contains(w), "`{w}` not in stderr: {stderr}");
    }
    assert!(!output.exists(), "{} was written", output.display());
}

/// A small valid scene: a glass sphere over a floor, lit by one light.
const TINY: &str = r#"[camera]
position = [0.0, 2.0, 8.0]
look_at = [0.0, 0.0, 0.0]

[[lights]]
type = "point"
position = [0.0, 6.0, 0.0]
energy = 10.0

[materials.floor]
diffuse = 0.8

[materials.glass]
transparency = 0.9
refractive_index = 1.5

[[shapes]]
type = "plane"
material = "floor"
point = [0.0, -1.0, 0.0]

[[shapes]]
type = "sphere"
material = "glass"
center = [0.0, 0.0, 0.0]
radius = 1.0
"#;

/// [`TINY`] with one field changed (`edit`: what is replaced and by what), rendered: refused at
/// `place` (line, column and field, after the file's path) with `message`.
#[track_caller]
fn assert_edit_rejected(name: &str, edit: (&str, &str), place: &str, message: &str) {
    let (dir, scene) = scratch_with(name, "bad.toml", TINY.replace(edit.0, edit.1));
    let output = dir.join("out.png");
    let out = render(&scene, &output, &[]);
    let place = format!("{}:{place}", scene.display());
    assert_rejected(&out, &output, &[&place, message]);
}

#[test]
fn a_bad_value_names_file_line_column_and_field_and_writes_nothing() {
    let edit = ("radius = 1.0", "radius = -1.0");
    assert_edit_rejected(
        "bad-value",
        edit,
        "26:10: shapes[1].radius: ",
        "must be greater than 0",
    );
}

#[test]
fn an_unknown_field_is_an_error() {
    let (edit, place) = (
        ("diffuse = 0.8", "difuse = 0.8"),
        "11:1: materials.floor.difuse: ",
    );
    assert_edit_rejected("unknown-field", edit, place, "did you mean `diffuse`?");
}

#[test]
fn a_file_that_is_not_toml_is_an_error() {
    let text = "# a scene\nsphere at the origin, radius 1\n";
    let (dir, scene) = scratch_with("not-toml", "notes.toml", text);
    let output = dir.join("out.png");
    let out = render(&scene, &output, &[]);
    let place = format!("{}:2:8: -: not valid TOML", scene.display());
    assert_rejected(&out, &output, &[&place]);
}

#[test]
fn a_missing_scene_file_is_an_error() {
    let dir = scratch("missing-scene");
    let scene = dir.join("nowhere.toml");
    let output = dir.join("out.png");
    let out = render(&scene, &output, &[]);
    assert_rejected(&out, &output, &["nowhere.toml"]);
}

#[test]
fn an_unknown_output_format_is_an_error_before_rendering() {
    let (dir, scene) = scratch_with("output-format", "tiny.toml", TINY);
    let output = dir.join("out.bmp");
    let out = render(&scene, &output, &[]);
    assert_rejected(&out, &output, &["out.bmp", "unsupported image format"]);
}

#[test]
fn a_missing_output_folder_is_an_error_before_rendering() {
    let (dir, scene) = scratch_with("output-folder", "tiny.toml", TINY);
    let output = dir.join("no-such-folder").join("out.png");
    let out = render(&scene, &output, &[]);
    assert_rejected(&out, &output, &["no-such-folder", "does not exist"]);
}

#[test]
fn a_tiny_render_succeeds_and_leaves_only_the_image() {
    let (dir, scene) = scratch_with("tiny-render", "tiny.toml", TINY);
    let output = dir.join("out.png");
    let out = render(
        &scene,
        &output,
        &["--width", "32", "--height", "24", "--photons", "1000"],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&output).expect("the image was written");
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    // The image was written through a temporary file; nothing of it is left over.
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["out.png", "tiny.toml"]);
}

/// The BSDF side of a Mitsuba scene on bad input (issue 9): a missing or corrupt texture file,
/// an unknown named material, a texture on a parameter that takes none; each exit 2 naming the
/// file, line and element, no image written.
#[test]
fn bad_mitsuba_materials_name_file_line_and_element() {
    let dir = scratch("mitsuba-materials");
    // A JPEG's start-of-image marker and then nothing a decoder can read.
    crate::support::write_in(&dir, "broken.jpg", b"\xff\xd8\xff\xe0 not really a JPEG");
    let cases = [
        (
            r#"<bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="missing.png"/></texture></bsdf>"#,
            vec![
                "scene.xml:4:",
                "texture[@name='reflectance']",
                "missing.png",
            ],
        ),
        (
            r#"<bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="broken.jpg"/></texture></bsdf>"#,
            vec![
                "scene.xml:4:",
                "texture[@name='reflectance']",
                "broken.jpg",
                "not a valid image",
            ],
        ),
        (
            r#"<bsdf type="roughconductor"><string name="material" value="Gold"/></bsdf>"#,
            vec![
                "scene.xml:4:",
                "string[@name='material']",
                "unknown conductor \"Gold\"",
            ],
        ),
        (
            r#"<bsdf type="dielectric"><texture type="checkerboard" name="int_ior"/></bsdf>"#,
            vec![
                "scene.xml:4:",
                "texture[@name='int_ior']",
                "found <texture>",
            ],
        ),
        (
            r#"<bsdf type="bumpmap"><texture type="checkerboard"/><bsdf type="diffuse"/></bsdf>"#,
            vec!["scene.xml:4:", "bsdf/texture", "checkerboard"],
        ),
    ];
    for (bsdf, words) in cases {
        let scene = crate::support::write_in(
            &dir,
            "scene.xml",
            format!(
                "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
            ),
        );
        let output = dir.join("out.exr");
        let out = render(&scene, &output, &[]);
        assert_rejected(&out, &output, &words);
    }
}

#[test]
fn a_scenes_render_layers_need_an_exr_and_the_command_line_overrides_them() {
    let (dir, scene) = scratch_with(
        "scene-layers",
        "layers.toml",
        format!(
            "{TINY}\n[render]\nintegrator = \"progressive\"\nlayers = [\"caustic\", \"depth\"]\n"
        ),
    );
    let small = ["--width", "16", "--height", "12", "--passes", "2"];
    let with = |more: &[&'static str]| [&small[..], more].concat();
    let png = dir.join("out.png");
    let out = render(&scene, &png, &small);
    assert_rejected(
        &out,
        &png,
        &["render.layers", "needs an .exr output", "--layers none"],
    );
    assert_succeeded(&render(&scene, &png, &with(&["--layers", "none"])));
    assert!(png.exists());
    let whitted = render(
        &scene,
        &dir.join("w.exr"),
        &with(&["--integrator", "whitted"]),
    );
    assert_rejected(
        &whitted,
        &dir.join("w.exr"),
        &["render.layers", "only the progressive and vcm integrators"],
    );

    let names = |exr: &Path| {
        let mut names: Vec<String> = caustic::io::image::read_exr_layers(exr)
            .unwrap()
            .layers
            .into_iter()
            .map(|l| l.name)
            .collect();
        names.sort();
        names
    };
    let exr = dir.join("out.exr");
    assert_succeeded(&render(&scene, &exr, &small));
    assert_eq!(names(&exr), ["caustic", "depth"]);
    assert_succeeded(&render(
        &scene,
        &exr,
        &with(&["--layers", "albedo,variance"]),
    ));
    assert_eq!(names(&exr), ["albedo", "variance"]);
}

/// Checks that `out` is a success, showing its stderr if not.
#[track_caller]
fn assert_succeeded(out: &Output) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {stderr}");
}

/// The `warning: ` lines of `out`'s stderr.
fn warnings(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .map(str::to_string)
        .collect()
}

/// A flag the chosen integrator does not read is one warning line, and the render goes on
/// (issue 16); the integrator chosen by the scene or by --integrator.
#[test]
fn a_flag_that_does_not_apply_to_the_integrator_is_one_warning() {
    let (dir, scene) = scratch_with("inapplicable-flags", "tiny.toml", TINY);
    let progressive_scene = dir.join("progressive.toml");
    let text = TINY.replace(
        "[[lights]]",
        "[render]\nintegrator = \"progressive\"\n\n[[lights]]",
    );
    std::fs::write(&progressive_scene, text).unwrap();
    let output = dir.join("out.png");
    let small = ["--width", "24", "--height", "16", "--spp", "1"];
    let run = |scene: &Path, extra: &[&str]| {
        let args: Vec<&str> = small.iter().chain(extra).copied().collect();
        let out = render(scene, &output, &args);
        assert_succeeded(&out);
        assert!(output.exists(), "{} was not written", output.display());
        std::fs::remove_file(&output).unwrap();
        warnings(&out)
    };

    // --global-photons under the progressive integrator, chosen by --integrator…
    let w = run(
        &scene,
        &["--integrator", "progressive", "--global-photons", "1000"],
    );
    assert_eq!(
        w,
        [
            "warning: --global-photons does not apply to the progressive integrator (chosen by \
          --integrator): it sets the photons of photon-mapping's global map; ignored"
        ]
    );
    // …or by the scene.
    let w = run(&progressive_scene, &["--global-photons", "1000"]);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with(
            "warning: --global-photons does not apply to the progressive integrator (chosen by \
             the scene)"
        ),
        "{w:?}"
    );
    // Each flag that does not apply is its own line; those that do give none.
    let w = run(
        &progressive_scene,
        &[
            "--photons",
            "500",
            "--gather-count",
            "20",
            "--photons-per-pass",
            "500",
            "--initial-radius",
            "0.2",
            "--caustic-map",
            "true",
        ],
    );
    let flags: Vec<&str> = w.iter().map(|l| l.split(' ').nth(1).unwrap()).collect();
    assert_eq!(flags, ["--photons", "--gather-count"], "{w:?}");
    // The scene's whitted integrator reads the caustic map's flags, not the progressive ones.
    let w = run(
        &scene,
        &[
            "--photons",
            "500",
            "--gather-radius",
            "0.5",
            "--photons-per-pass",
            "500",
        ],
    );
    assert_eq!(
        w,
        [
            "warning: --photons-per-pass does not apply to the whitted integrator (chosen by the \
          scene): it sets the caustic photons of a progressive pass (the light paths of a vcm \
          pass); whitted and photon-mapping take --photons; ignored"
        ]
    );
    // Photon mapping reads all of its own; without its global map, not the global map's.
    let pm = [
        "--integrator",
        "photon-mapping",
        "--photons",
        "500",
        "--global-photons",
        "500",
        "--final-gather-rays",
        "1",
    ];
    assert_eq!(run(&scene, &pm), Vec::<String>::new());
    let w = run(&scene, &[&pm[..], &["--global-map", "false"]].concat());
    let flags: Vec<&str> = w.iter().map(|l| l.split(' ').nth(1).unwrap()).collect();
    assert_eq!(flags, ["--global-photons", "--final-gather-rays"], "{w:?}");
    assert!(
        w[0].contains("without the global map, which --global-map false turns off"),
        "{w:?}"
    );
    // No integrator-specific flag: no warning.
    assert_eq!(run(&progressive_scene, &[]), Vec::<String>::new());
}
