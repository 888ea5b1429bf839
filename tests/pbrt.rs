//! pbrt-v4 scenes (`src/io/scene/pbrt/`): scenes written in pbrt's format render as the same
//! scenes written by hand in Mitsuba 3's (`tests/pbrt_scenes/twins/`), the right way round;
//! bad input is refused with its file and line; and the reader survives mangled input.
//!
//! pbrt-v4 itself is not installed here: the equivalence is against hand translations, each
//! twin's world mirrored in x because Mitsuba's camera is right-handed and pbrt's is not (so
//! a twin that rendered the same picture without the mirror would prove the reader wrong).

use crate::common::{image, load};
use caustic::color::Rgb;
use caustic::film::Image;
use caustic::io::scene::{LoadOptions, Loaded, load_scene_with, parse_scene_bytes};
use std::path::{Path, PathBuf};

/// The folder `name` under cargo's scratch directory for tests, created if need be (the tests
/// sharing one write files of different names there).
fn work_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pbrt_scenes")
}

/// The mean colour of the pixel columns `x0..x1`.
fn mean_columns(image: &Image, x0: usize, x1: usize) -> Rgb {
    let w = image.width as usize;
    let mut sum = Rgb::ZERO;
    let mut n = 0;
    for (i, p) in image.pixels.iter().enumerate() {
        if (x0..x1).contains(&(i % w)) {
            sum += *p;
            n += 1;
        }
    }
    sum / n as f32
}

fn mean(image: &Image) -> Rgb {
    mean_columns(image, 0, image.width as usize)
}

/// The pbrt scene `name` and its Mitsuba twin, rendered.
fn pair(name: &str) -> (Image, Image) {
    let pbrt = load(&folder().join(format!("{name}.pbrt")));
    let twin = load(&folder().join(format!("twins/{name}.xml")));
    (image(&pbrt.scene), image(&twin.scene))
}

#[test]
fn a_point_lit_plane_renders_bit_for_bit_as_its_twin() {
    // A point light and a flat patch: every step of the render is mirror-symmetric, so the
    // mirrored twin gives the same image to the bit.
    let (pbrt, twin) = pair("point_plane");
    assert_eq!(pbrt.width, twin.width);
    assert_eq!(pbrt.height, twin.height);
    assert!(
        pbrt.pixels == twin.pixels,
        "the images differ: means {} and {}",
        mean(&pbrt),
        mean(&twin)
    );
    assert!(mean(&pbrt).min_element() > 0.01, "the plane is lit");
}

/// The luminance of the means of the whole image and of its left and right thirds.
fn region_means(image: &Image) -> [f32; 3] {
    let w = image.width as usize;
    [(0, w), (0, w / 3), (w - w / 3, w)]
        .map(|(x0, x1)| caustic::color::luminance(mean_columns(image, x0, x1)))
}

/// The scene `name` from `path`, rendered with seeds `0..SEEDS`: each region's mean over the
/// seeds, and the standard error of that mean (from the spread between seeds).
fn seeded_means(path: &Path) -> ([f32; 3], [f32; 3]) {
    let mut loaded = load(path);
    let runs: Vec<[f32; 3]> = (0..SEEDS)
        .map(|seed| {
            loaded.scene.settings.seed = seed;
            region_means(&image(&loaded.scene))
        })
        .collect();
    let n = SEEDS as f32;
    let mean = std::array::from_fn(|r| runs.iter().map(|m| m[r]).sum::<f32>() / n);
    let error = std::array::from_fn(|r| {
        let var = runs.iter().map(|m| (m[r] - mean[r]).powi(2)).sum::<f32>() / (n - 1.0);
        (var / n).sqrt()
    });
    (mean, error)
}

/// Renders of each scene with independent seeds.
const SEEDS: u64 = 6;

/// The pbrt scene `name` and its twin agree in the means of the whole image and of its left
/// and right thirds within four standard errors of their difference — a z-test at the noise
/// the renders themselves show, which must be small (under 2 %) for the test to mean anything.
#[track_caller]
fn assert_matches_twin(name: &str) {
    let (a, ea) = seeded_means(&folder().join(format!("{name}.pbrt")));
    let (b, eb) = seeded_means(&folder().join(format!("twins/{name}.xml")));
    for (r, what) in ["image", "left third", "right third"].iter().enumerate() {
        let sigma = (ea[r] * ea[r] + eb[r] * eb[r]).sqrt();
        assert!(
            sigma < 0.02 * b[r],
            "{name}: the {what}'s noise ({sigma}) is too large to compare means of {}",
            b[r]
        );
        assert!(
            (a[r] - b[r]).abs() < 4.0 * sigma,
            "{name}: the {what}'s mean is {} from pbrt, {} from the twin: {:.1} standard errors \
             apart",
            a[r],
            b[r],
            (a[r] - b[r]).abs() / sigma
        );
    }
}

#[test]
fn a_cornell_box_with_an_area_light_and_a_glass_sphere_matches_its_twin() {
    // The mirrored light's photons leave in frames that are not mirror images of each other,
    // so the noise differs and the images agree in the mean only.
    assert_matches_twin("cornell");
}

#[test]
fn instanced_meshes_under_a_distant_light_and_a_sky_match_their_twin() {
    assert_matches_twin("instances");
}

#[test]
fn the_image_is_not_mirrored() {
    // cornell.pbrt's red wall is at world +x, its green one at -x, seen from +z looking down
    // -z with +y up: pbrt's left-handed camera shows +x on the left.
    let pbrt = image(&load(&folder().join("cornell.pbrt")).scene);
    let w = pbrt.width as usize;
    let (left, right) = (
        mean_columns(&pbrt, 0, w / 4),
        mean_columns(&pbrt, w - w / 4, w),
    );
    assert!(left.x > 1.5 * left.y, "the left is red: {left}");
    assert!(right.y > 1.5 * right.x, "the right is green: {right}");
}

/// Loads pbrt text written to a file of its own (for the scenes made up here).
fn load_text(name: &str, text: &str) -> Result<Loaded, String> {
    let dir = work_dir("pbrt");
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    load_scene_with(&path, &LoadOptions::default()).map_err(|e| e.to_string())
}

const WORLD: &str = "WorldBegin\nShape \"sphere\"\n";

#[test]
fn a_mirroring_camera_transform_gives_a_right_handed_camera() {
    // Scenes converted from right-handed tools begin with `Scale -1 1 1`: their camera is
    // then Mitsuba's, and the image is the same way round as in Mitsuba.
    use caustic::camera::Handedness;
    let plain = load_text(
        "plain.pbrt",
        &format!("LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\"\n{WORLD}"),
    )
    .unwrap();
    let flipped = load_text(
        "flipped.pbrt",
        &format!("Scale -1 1 1\nLookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\"\n{WORLD}"),
    )
    .unwrap();
    assert_eq!(plain.scene.camera.handedness, Handedness::Left);
    assert_eq!(flipped.scene.camera.handedness, Handedness::Right);
    assert_eq!(plain.scene.camera.position, flipped.scene.camera.position);
    // The two images are each other's mirror.
    let rays = |l: &Loaded| l.scene.camera.rays().ray(10.0, 300.0, (0.5, 0.5)).dir;
    let (a, b) = (rays(&plain), rays(&flipped));
    assert!(
        (a.x + b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6,
        "{a} {b}"
    );
}

#[test]
fn the_field_of_view_spans_the_shorter_side() {
    let scene = |w: u32, h: u32| {
        load_text(
            &format!("fov_{w}x{h}.pbrt"),
            &format!(
                "LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\" \"float fov\" 60\n\
                 Film \"rgb\" \"integer xresolution\" {w} \"integer yresolution\" {h}\n{WORLD}"
            ),
        )
        .unwrap()
        .scene
        .camera
    };
    // Landscape: the vertical side is the shorter, and caustic's fov is vertical.
    assert_eq!(scene(40, 20).fov_y_degrees(), Some(60.0));
    // Portrait: 60° across, so tan(fov_y / 2) = tan 30° · 2.
    let fov_y = scene(20, 40).fov_y_degrees().unwrap();
    let expected = 2.0 * (30f32.to_radians().tan() * 2.0).atan().to_degrees();
    assert!((fov_y - expected).abs() < 1e-4, "{fov_y} vs {expected}");
}

#[test]
fn light_power_and_blackbodies_are_normalised_as_in_pbrt() {
    let loaded = load_text(
        "lights.pbrt",
        &format!(
            "LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\"\n{WORLD}\
             LightSource \"point\" \"rgb I\" [1 0.5 0.25] \"float power\" 10\n\
             LightSource \"point\" \"blackbody I\" 3000 \"float scale\" 2\n\
             LightSource \"spot\" \"rgb I\" [1 1 1] \"float power\" 10 \"float coneangle\" 30 \
             \"float conedeltaangle\" 0\n\
             AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1] \"float power\" 10\n\
             Translate 0 3 0\nShape \"disk\" \"float radius\" 0.5\nAttributeEnd\n"
        ),
    )
    .unwrap();
    use caustic::light::Light;
    let pi = std::f32::consts::PI;
    let [
        Light::Point(a),
        Light::Point(b),
        Light::Spot(s),
        Light::Area(area),
    ] = &loaded.scene.lights[..]
    else {
        panic!("{:?}", loaded.scene.lights);
    };
    // The rgb's own luminance is not divided out (pbrt divides by its illuminant's only).
    let expected = Rgb::new(1.0, 0.5, 0.25) * (10.0 / (4.0 * pi));
    assert!(
        (a.intensity - expected).abs().max_element() < 1e-6,
        "{}",
        a.intensity
    );
    // A blackbody has unit luminance before its scale.
    let y = caustic::color::luminance(b.intensity);
    assert!((y - 2.0).abs() < 1e-3, "{}", b.intensity);
    assert!(b.intensity.x > b.intensity.z, "3000 K is reddish");
    // A sharp spot of half-angle 30° emits its power into 2π (1 − cos 30°).
    let k = 2.0 * pi * (1.0 - 30f32.to_radians().cos());
    assert!((s.intensity.x - 10.0 / k).abs() < 1e-4, "{}", s.intensity);
    // An area light's radiance is power / (π A) on a one-sided disk of radius 0.5.
    let l = 10.0 / (pi * pi * 0.25);
    match &area.radiance {
        caustic::texture::Textured::Constant(c) => assert!((c.x - l).abs() < 1e-3, "{c}"),
        t => panic!("{t:?}"),
    }
}

#[test]
fn an_equal_area_sky_image_lights_from_where_pbrt_puts_it() {
    // An equal-area map bright in its inner diamond only, pbrt's +z hemisphere of light space,
    // turned by `Rotate -90 1 0 0` (as pbrt scenes turn their z-up skies) to light from +y.
    let dir = work_dir("pbrt");
    let n = 32u32;
    let pixels = (0..n * n)
        .map(|i| {
            let (u, v) = ((i % n) as f32 + 0.5, (i / n) as f32 + 0.5);
            let (u, v) = (2.0 * u / n as f32 - 1.0, 2.0 * v / n as f32 - 1.0);
            if u.abs() + v.abs() < 1.0 {
                Rgb::splat(2.0)
            } else {
                Rgb::ZERO
            }
        })
        .collect();
    let sky = Image {
        width: n,
        height: n,
        pixels,
    };
    caustic::io::image::write_image(&sky, &dir.join("sky.exr"), 0.0).unwrap();
    let loaded = load_text(
        "sky.pbrt",
        &format!(
            "{CAMERA}WorldBegin\nAttributeBegin\nRotate -90 1 0 0\n\
             LightSource \"infinite\" \"string filename\" \"sky.exr\" \"float scale\" 1.5\n\
             AttributeEnd\nShape \"sphere\"\n"
        ),
    )
    .unwrap();
    let sky = &loaded.scene.lights[0];
    let at = |d: caustic::geometry::Vec3| sky.radiance_at_infinity(d).x;
    assert!(
        (at(caustic::geometry::Vec3::Y) - 3.0).abs() < 1e-4,
        "{}",
        at(caustic::geometry::Vec3::Y)
    );
    // (Exactly at the south pole caustic's map wraps to its top row: a direction off it.)
    assert_eq!(
        at(caustic::geometry::Vec3::new(0.01, -1.0, 0.0).normalize()),
        0.0
    );
    assert!(at(caustic::geometry::Vec3::new(0.3, 0.8, -0.5).normalize()) > 2.9);
    assert_eq!(
        at(caustic::geometry::Vec3::new(0.3, -0.5, 0.8).normalize()),
        0.0
    );
}

/// Runs `caustic render` on pbrt text; returns the exit code and standard error.
fn run(name: &str, text: &str) -> (Option<i32>, String, PathBuf) {
    let dir = work_dir("pbrt-cli");
    let scene = dir.join(name);
    std::fs::write(&scene, text).unwrap();
    let output = dir.join(format!("{name}.exr"));
    let _ = std::fs::remove_file(&output);
    let out = crate::common::render_command(&scene, &output);
    assert!(!output.exists(), "an image was written for bad input");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        scene,
    )
}

#[track_caller]
fn assert_refused(name: &str, text: &str, line_column: &str, words: &[&str]) {
    let (code, stderr, scene) = run(name, text);
    assert_eq!(code, Some(2), "{stderr}");
    let place = format!("{}:{line_column}", scene.display());
    assert!(stderr.contains(&place), "`{place}` not in: {stderr}");
    crate::common::assert_says(&stderr, words);
}

const CAMERA: &str = "LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\"\n";

#[test]
fn bad_input_is_refused_at_its_file_and_line() {
    assert_refused(
        "directive.pbrt",
        &format!("{CAMERA}WorldBegn\n"),
        "3:1",
        &["unknown directive `WorldBegn`", "did you mean `WorldBegin`"],
    );
    assert_refused(
        "parameter.pbrt",
        &format!("{CAMERA}WorldBegin\nShape \"sphere\" \"float radus\" 2\n"),
        "4:16",
        &["unknown parameter `radus`", "did you mean `radius`"],
    );
    assert_refused(
        "type.pbrt",
        &format!("{CAMERA}WorldBegin\nShape \"sphere\" \"flaot radius\" 2\n"),
        "4:16",
        &["unknown parameter type `flaot`", "did you mean `float`"],
    );
    assert_refused(
        "shape.pbrt",
        &format!("{CAMERA}WorldBegin\n\n  Shape \"spehre\"\n"),
        "5:3",
        &["unknown shape \"spehre\"", "did you mean \"sphere\""],
    );
    assert_refused(
        "material.pbrt",
        &format!(
            "{CAMERA}WorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.5 1.5 0.5]\nShape \"sphere\"\n"
        ),
        "4:38",
        &["reflectance", "[0, 1]"],
    );
    assert_refused(
        "medium.pbrt",
        &format!("{CAMERA}MakeNamedMedium \"fog\" \"string type\" \"homogeneous\"\nWorldBegin\n"),
        "3:1",
        &["MakeNamedMedium", "participating media"],
    );
    assert_refused(
        "string.pbrt",
        &format!("{CAMERA}WorldBegin\nShape \"sphere"),
        "4:7",
        &["not closed"],
    );
    assert_refused(
        "include.pbrt",
        &format!("{CAMERA}WorldBegin\nInclude \"missing.pbrt\"\n"),
        "4:1",
        &["cannot find the file", "missing.pbrt"],
    );
    assert_refused("empty.pbrt", "", "1:1", &["no WorldBegin"]);
}

#[test]
fn an_error_in_an_included_file_names_that_file() {
    let dir = work_dir("pbrt-cli");
    let geometry = "# shapes\nShape \"sphere\" \"float radius\" -1\n";
    crate::support::write_in(&dir, "geometry.pbrt", geometry);
    let (code, stderr, _) = run(
        "includer.pbrt",
        &format!("{CAMERA}WorldBegin\nInclude \"geometry.pbrt\"\n"),
    );
    assert_eq!(code, Some(2), "{stderr}");
    let place = format!("{}:2:31", dir.join("geometry.pbrt").display());
    assert!(stderr.contains(&place), "`{place}` not in: {stderr}");
    assert!(stderr.contains("greater than 0"), "{stderr}");
}

#[test]
fn includes_and_imports_read_their_files_in_place() {
    let dir = work_dir("pbrt");
    let parts = "Material \"dielectric\"\nTranslate 0 1 0\nShape \"sphere\"\n";
    crate::support::write_in(&dir, "parts.pbrt", parts);
    let [included, imported] = ["Include", "Import"].map(|directive| {
        let text = format!("{CAMERA}WorldBegin\n{directive} \"parts.pbrt\"\nShape \"sphere\"\n");
        load_text(
            &format!("{}_in_place.pbrt", directive.to_lowercase()),
            &text,
        )
        .unwrap()
    });
    let centre = |l: &Loaded, i: usize| l.scene.objects[i].shape.bounds().unwrap().center().y;
    // An Include's transform stays in force after it; an Import's does not.
    assert_eq!((centre(&included, 0), centre(&included, 1)), (1.0, 1.0));
    assert_eq!((centre(&imported, 0), centre(&imported, 1)), (1.0, 0.0));
    // A file including itself is caught.
    crate::support::write_in(&dir, "loop.pbrt", "Include \"loop.pbrt\"\n");
    let e = load_text(
        "loop_main.pbrt",
        &format!("{CAMERA}WorldBegin\nInclude \"loop.pbrt\"\n"),
    )
    .unwrap_err();
    assert!(e.contains("nest more than"), "{e}");
}

/// A small deterministic generator (xorshift), so the mangled inputs are the same every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

#[test]
fn mangled_scenes_are_refused_without_a_panic() {
    // The fuzz target's (fuzz/fuzz_targets/pbrt_scene.rs) entry point, on each test scene
    // mangled a few thousand ways: bytes dropped, repeated, replaced by the format's own
    // punctuation and words. Every result must be a scene or an error, never a panic.
    let words: &[&[u8]] = &[
        b"[",
        b"]",
        b"\"",
        b"#",
        b"-",
        b"1e40",
        b"nan",
        b"AttributeEnd",
        b"ObjectEnd",
        b"WorldBegin",
        b"\"float radius\"",
        b"\"integer indices\" [0 1 9]",
        b"Include \"x\"",
        b"Shape \"sphere\"",
        b"ReverseOrientation",
        b"0",
        b"\"string type\" \"mix\"",
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut seeds = Vec::new();
    for name in ["cornell.pbrt", "point_plane.pbrt", "instances.pbrt"] {
        seeds.push(std::fs::read(folder().join(name)).unwrap());
    }
    let path = folder().join("mangled.pbrt");
    let mut accepted = 0;
    for i in 0..3000 {
        let mut bytes = seeds[i % seeds.len()].clone();
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(bytes.len());
            match rng.below(4) {
                0 => {
                    let end = (at + rng.below(40)).min(bytes.len());
                    bytes.drain(at..end);
                }
                1 => {
                    let end = (at + rng.below(40)).min(bytes.len());
                    let copy = bytes[at..end].to_vec();
                    bytes.splice(at..at, copy);
                }
                2 => {
                    let w = words[rng.below(words.len())];
                    bytes.splice(at..at, w.iter().copied());
                }
                _ => {
                    if at < bytes.len() {
                        bytes[at] = rng.next() as u8;
                    }
                }
            }
        }
        if parse_scene_bytes(bytes, &path).is_ok() {
            accepted += 1;
        }
    }
    // Some mangled scenes still read (a digit changed), most do not.
    assert!(accepted > 0 && accepted < 3000, "{accepted} accepted");
}
