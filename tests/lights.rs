//! The lights against physics and against Mitsuba 3.
//!
//! - Furnaces: under a constant environment of radiance 1, a scene whose surfaces all keep
//!   the light they receive (white diffuse, lossless glass) is radiance 1 everywhere — the
//!   steady state `L = 1` solves the rendering equation. The glass ball on a white floor
//!   puts the floor's light through the caustic photon map, whose photons of the environment
//!   enter through the entry disc: every route of the light at infinity is checked.
//! - Mitsuba references in `tests/reference/lights/` (64 × 64, made with
//!   `tests/reference/make_references.sh tests/reference/lights/*.xml`): the environment map
//!   seen directly (its mapping and `to_world`), a glass ball's caustic under an environment
//!   map's sun and under a directional light with a constant sky, and a projector with a
//!   textured area light. Image mean within 2 % and the relative RMSE
//!   `sqrt(mean((a − b)²)) / mean(b)` within both images' noise + 5 %; the mean over the
//!   caustic within 5 % (3 % in the long run), where the photon map's blur and both noises
//!   meet.
//!
//! The quick checks run in `cargo test`; `cargo test --release --test integration lights:: -- --ignored`
//! runs the same comparisons with many more passes (minutes).

use caustic::color::luminance;
use caustic::compare::{region_mean, specular_mask};
use caustic::film::Image;
use caustic::io::image::{ExrCompression, read_exr, write_exr};
use caustic::io::scene::{load_scene, toml as scene_toml};
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::Scene;
use std::path::{Path, PathBuf};

fn render_image(scene: &Scene) -> Image {
    render(scene, &Progress::hidden()).image
}

fn mean_luminance(image: &Image, keep: impl Fn(usize) -> bool) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (i, p) in image.pixels.iter().enumerate() {
        if keep(i) {
            sum += f64::from(luminance(*p));
            n += 1;
        }
    }
    sum / n as f64
}

/// A white furnace scene: `lights` and `shapes` (TOML) under the camera looking down at the
/// origin.
fn furnace(lights: &str, shapes: &str, passes: u32) -> Scene {
    let text = format!(
        r#"
[camera]
position = [0.3, 3.0, 2.2]
look_at = [0.0, 0.4, 0.0]
fov = 40.0
width = 32
height = 24
background = [0.0, 0.0, 0.0]

[render]
integrator = "progressive"
passes = {passes}
max_depth = 64

[materials.white]
type = "diffuse"
reflectance = [1.0, 1.0, 1.0]

[materials.glass]
type = "dielectric"
int_ior = 1.5

{lights}
{shapes}
"#
    );
    scene_toml::parse(&text, &std::env::temp_dir().join("furnace.toml")).unwrap()
}

const WHITE_BALL: &str = r#"
[[shapes]]
type = "sphere"
center = [0.0, 0.4, 0.0]
radius = 0.8
material = "white"
"#;

const GLASS_ON_FLOOR: &str = r#"
[[shapes]]
type = "rectangle"
size = [8.0, 8.0, 1.0]
transform = { rotate = [-90.0, 0.0, 0.0] }
material = "white"

[[shapes]]
type = "sphere"
center = [0.0, 0.6, 0.0]
radius = 0.5
material = "glass"
"#;

/// Checks that `image` is 1 everywhere up to noise: its mean within `mean_tol`, and the mean
/// of every 4 × 4 pixel block (where a wrong part of a mapping or a misplaced density would
/// show, with a sixteenth of a pixel's variance) within `block_tol`. Every pixel is finite.
fn assert_furnace(image: &Image, mean_tol: f64, block_tol: f64, what: &str) {
    assert!(image.pixels.iter().all(|p| p.is_finite()), "{what}");
    let mean = mean_luminance(image, |_| true);
    let w = image.width as usize;
    let mut worst = 0.0f64;
    for by in 0..image.height as usize / 4 {
        for bx in 0..w / 4 {
            let block = mean_luminance(image, |i| i % w / 4 == bx && i / w / 4 == by);
            worst = worst.max((block - 1.0).abs());
        }
    }
    eprintln!("{what}: mean {mean:.4}, worst 4 × 4 block off by {worst:.4}");
    assert!((mean - 1.0).abs() < mean_tol, "{what}: mean {mean}");
    assert!(worst < block_tol, "{what}: a 4 × 4 block is off by {worst}");
}

/// A white diffuse ball under a constant sky of radiance 1 renders 1: the sky seen directly,
/// and the ball lit by it through next-event estimation and BSDF sampling weighed by MIS.
#[test]
fn a_white_ball_under_a_constant_sky_is_one() {
    let lights = "[[lights]]\ntype = \"constant\"\nradiance = [1.0, 1.0, 1.0]\n";
    let image = render_image(&furnace(lights, WHITE_BALL, 64));
    assert_furnace(&image, 0.005, 0.03, "constant sky, white ball");
}

/// The photon-mapping integrator too: next-event estimation of the sky on the ball, the sky
/// seen by the camera.
#[test]
fn the_photon_mapping_integrator_renders_the_constant_sky_furnace() {
    let lights = "[[lights]]\ntype = \"constant\"\nradiance = [1.0, 1.0, 1.0]\n";
    let mut scene = furnace(lights, WHITE_BALL, 1);
    scene.settings.integrator = caustic::scene::Integrator::PhotonMapping;
    scene.settings.samples_per_pixel = 1024;
    let image = render_image(&scene);
    assert_furnace(
        &image,
        0.005,
        0.03,
        "photon mapping, constant sky, white ball",
    );
}

/// The same with an environment map of constant texels (its importance sampling is then
/// uniform in the image, not over the sphere: the density `p / (2π² sin θ)` must be right for
/// MIS to sum to 1), turned and scaled.
#[test]
fn a_white_ball_under_a_flat_environment_map_is_one() {
    let dir = std::env::temp_dir().join(format!("caustic-lights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = dir.join("flat.exr");
    let flat = Image {
        width: 16,
        height: 8,
        pixels: vec![caustic::color::Rgb::splat(0.5); 16 * 8],
    };
    write_exr(&flat, &[], &[], &map, ExrCompression::None).unwrap();
    let lights = format!(
        "[[lights]]\ntype = \"envmap\"\nfile = {:?}\nscale = 2.0\nrotate = [20.0, 30.0, 0.0]\n",
        map.display().to_string()
    );
    let image = render_image(&furnace(&lights, WHITE_BALL, 64));
    assert_furnace(&image, 0.005, 0.03, "flat environment map, white ball");
    std::fs::remove_dir_all(&dir).ok();
}

/// A lossless glass ball on a white floor under a constant sky renders 1 everywhere: the
/// camera's specular paths through the glass, the floor's direct light, and the floor's
/// caustic (sky → glass → floor), which comes from the caustic photon map — photons of the
/// constant light entering through the disc aimed at the glass. A photon map that lost or
/// doubled the entry disc's flux would show under the ball.
#[test]
fn a_glass_ball_on_a_white_floor_under_a_constant_sky_is_one() {
    let lights = "[[lights]]\ntype = \"constant\"\nradiance = [1.0, 1.0, 1.0]\n";
    let scene = furnace(lights, GLASS_ON_FLOOR, 128);
    let image = render_image(&scene);
    // Noise and the photon map's blur: the mean within 1.5 %, blocks within 4 %.
    assert_furnace(
        &image,
        0.015,
        0.04,
        "constant sky, glass ball on a white floor",
    );
    // The floor next to the ball, where the caustic map brings much of the light: the
    // region below the ball's centre in the image.
    let (w, h) = (image.width as usize, image.height as usize);
    let under = mean_luminance(&image, |i| {
        let (x, y) = (i % w, i / w);
        (w / 3..2 * w / 3).contains(&x) && (h / 2..h).contains(&y)
    });
    assert!((under - 1.0).abs() < 0.03, "around the ball: {under}");
}

/// A reference scene of `tests/reference/lights/`.
struct Case {
    name: &'static str,
    /// Passes of the quick check (the `--ignored` one takes 16 times more).
    passes: u32,
    /// The pixel rectangle `[x0, x1) × [y0, y1)` around a caustic, whose mean must match too.
    caustic: Option<(u32, u32, u32, u32)>,
}

const ENVMAP_VIEW: Case = Case {
    name: "envmap_view",
    passes: 64,
    caustic: None,
};
const SKY_CAUSTIC: Case = Case {
    name: "sky_caustic",
    passes: 192,
    // The sun's focused spot behind the glass ball.
    caustic: Some((30, 28, 40, 36)),
};
const SUN_CAUSTIC: Case = Case {
    name: "sun_caustic",
    passes: 128,
    caustic: Some((30, 30, 42, 38)),
};
const PROJECTOR_GLOW: Case = Case {
    name: "projector_glow",
    passes: 128,
    caustic: None,
};

fn reference_path(name: &str, ext: &str) -> PathBuf {
    Path::new("tests/reference/lights").join(format!("{name}.{ext}"))
}

/// The reference's own noise in the headline metric (its JSON's `relative_rmse_noise`).
fn reference_noise(name: &str) -> f64 {
    let text = std::fs::read_to_string(reference_path(name, "json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["relative_rmse_noise"].as_f64().unwrap()
}

fn render_case(case: &Case, passes: u32, seed: u64) -> (Image, Vec<bool>) {
    let mut scene = load_scene(&reference_path(case.name, "xml")).unwrap();
    scene.settings.passes = Some(passes);
    scene.settings.seed = seed;
    let mask = specular_mask(&scene, 4);
    (render_image(&scene), mask)
}

/// caustic against Mitsuba on `case`: image mean within 2 %, relative RMSE within both
/// noises + 5 %.
fn check(case: &Case, passes: u32, caustic_tolerance: f64) {
    let reference = read_exr(&reference_path(case.name, "exr")).unwrap();
    let (a, mask) = render_case(case, passes, 1);
    let (b, _) = render_case(case, passes, 2);
    let sigma_ref = reference_noise(case.name);
    let two = crate::support::two_renders_against((&a, &b), &reference, &mask, sigma_ref, |c| {
        c.relative_rmse
    });
    let (mean, c, sigma_ours, allowed) = (two.mean, two.comparison, two.sigma_ours, two.allowed);
    eprintln!(
        "{}: {passes} passes × 2, mean ratio {:.4}, relative RMSE {:.4} (allowed {allowed:.4}: \
         σ_ref {sigma_ref:.4}, σ_ours {sigma_ours:.4}), {} pixels compared",
        case.name, c.mean_ratio, c.relative_rmse, c.pixels
    );
    crate::support::assert_agrees(case.name, c.mean_ratio, c.relative_rmse, allowed);
    if let Some(region) = case.caustic {
        let ratio =
            region_mean(&mean, Some(&mask), region) / region_mean(&reference, Some(&mask), region);
        eprintln!("{}: caustic region mean ratio {ratio:.4}", case.name);
        assert!(
            (ratio - 1.0).abs() < caustic_tolerance,
            "{}: caustic region mean ratio {ratio}",
            case.name
        );
    }
}

#[test]
fn the_environment_map_is_seen_where_mitsuba_shows_it() {
    check(&ENVMAP_VIEW, ENVMAP_VIEW.passes, 0.0);
}

#[test]
fn an_environment_maps_sun_makes_mitsubas_caustic() {
    check(&SKY_CAUSTIC, SKY_CAUSTIC.passes, 0.05);
}

#[test]
fn a_directional_sun_and_a_constant_sky_match_mitsuba() {
    check(&SUN_CAUSTIC, SUN_CAUSTIC.passes, 0.05);
}

#[test]
fn a_projector_and_a_textured_area_light_match_mitsuba() {
    check(&PROJECTOR_GLOW, PROJECTOR_GLOW.passes, 0.0);
}

/// All four with 16 times the passes: `cargo test --release --test integration lights:: -- --ignored`.
#[test]
#[ignore = "minutes; cargo test --release --test integration lights:: -- --ignored"]
fn the_light_references_match_closely() {
    for case in [&ENVMAP_VIEW, &SKY_CAUSTIC, &SUN_CAUSTIC, &PROJECTOR_GLOW] {
        check(case, case.passes * 16, 0.03);
    }
}

// ---------------------------------------------------------------------------------------------
// Reading the lights: Mitsuba's parameters and defaults, the TOML lights, errors at their place
// ---------------------------------------------------------------------------------------------

use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::io::scene::SceneError;
use caustic::light::Light;

/// A Mitsuba scene of `body`, as if it were a file in tests/reference/lights/ (so that
/// `sky.exr`, `slide.png` and `glow.png` are found).
fn mitsuba(body: &str) -> Result<Scene, SceneError> {
    let text =
        format!("<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n{body}\n</scene>\n");
    caustic::io::scene::mitsuba::parse(&text, Path::new("tests/reference/lights/test.xml"))
}

#[track_caller]
fn only_light(body: &str) -> Light {
    let mut scene = mitsuba(body).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.lights.len(), 1);
    scene.lights.pop().unwrap()
}

/// The error of `body`, which must be at the line holding `needle` and name `field`, with
/// every one of `words` in its message.
#[track_caller]
fn mitsuba_error(body: &str, needle: &str, field: &str, words: &[&str]) {
    let e = match mitsuba(body) {
        Ok(_) => panic!("loaded: {body}"),
        Err(e) => e,
    };
    let line = 3 + body[..body.find(needle).expect("needle")]
        .matches('\n')
        .count();
    assert_eq!(e.line, line, "line of: {e}");
    assert_eq!(e.field, field, "field of: {e}");
    for w in words {
        assert!(e.message.contains(w), "`{w}` not in: {e}");
    }
}

#[track_caller]
fn close_v(a: Vec3, b: Vec3) {
    assert!((a - b).length() < 1e-5, "{a} vs {b}");
}

#[test]
fn mitsuba_lights_at_infinity_take_mitsubas_parameters_and_defaults() {
    // directional: along +z, irradiance 1 by default; `direction` normalised; or to_world's +z.
    let Light::Directional(d) = only_light(r#"<emitter type="directional"/>"#) else {
        panic!()
    };
    close_v(d.direction, Vec3::Z);
    assert_eq!(d.irradiance, Rgb::ONE);
    let Light::Directional(d) = only_light(
        r#"<emitter type="directional"><vector name="direction" x="0" y="-2" z="0"/>
           <rgb name="irradiance" value="3, 2, 1"/></emitter>"#,
    ) else {
        panic!()
    };
    close_v(d.direction, -Vec3::Y);
    assert_eq!(d.irradiance, Rgb::new(3.0, 2.0, 1.0));
    let Light::Directional(d) = only_light(
        r#"<emitter type="directional"><transform name="to_world"><rotate x="1" angle="90"/>
           </transform></emitter>"#,
    ) else {
        panic!()
    };
    close_v(d.direction, -Vec3::Y);
    // constant: radiance 1 by default.
    let Light::Constant(c) = only_light(r#"<emitter type="constant"/>"#) else {
        panic!()
    };
    assert_eq!(c.radiance, Rgb::ONE);
    let Light::Constant(c) =
        only_light(r#"<emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>"#)
    else {
        panic!()
    };
    assert_eq!(c.radiance, Rgb::splat(0.5));
    // envmap: `scale` multiplies, `to_world` turns the map.
    let Light::Environment(plain) =
        only_light(r#"<emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>"#)
    else {
        panic!()
    };
    let Light::Environment(turned) = only_light(
        r#"<emitter type="envmap"><string name="filename" value="sky.exr"/>
           <float name="scale" value="1.5"/>
           <transform name="to_world"><rotate y="1" angle="30"/></transform></emitter>"#,
    ) else {
        panic!()
    };
    assert_eq!((plain.scale(), turned.scale()), (1.0, 1.5));
    let turn = glam::Mat3A::from_rotation_y(30f32.to_radians());
    for d in [
        Vec3::new(0.3, 0.5, -0.8),
        Vec3::new(-0.9, 0.1, 0.2),
        Vec3::Y,
    ] {
        let d = d.normalize();
        let want = plain.radiance(d) * 1.5;
        let got = turned.radiance(turn * d);
        assert!(
            (got - want).abs().max_element() < 1e-3 * want.max_element(),
            "{d}"
        );
    }
    assert!(plain.radiance_integral().min_element() > 0.0);
}

#[test]
fn mitsuba_projectors_and_textured_area_lights_are_read() {
    let Light::Projector(p) = only_light(
        r#"<emitter type="projector">
            <texture type="bitmap" name="irradiance"><string name="filename" value="slide.png"/></texture>
            <float name="scale" value="4"/>
            <float name="fov" value="30"/>
            <transform name="to_world"><lookat origin="0, 1, 2" target="0, 1, -1" up="0, 1, 0"/></transform>
        </emitter>"#,
    ) else {
        panic!()
    };
    close_v(p.position, Vec3::new(0.0, 1.0, 2.0));
    close_v(p.axis(), -Vec3::Z);
    // Outside the 30° field of view (horizontal) nothing is projected.
    assert_eq!(
        p.intensity(Vec3::new(0.5, 0.0, -1.0).normalize()),
        Rgb::ZERO
    );
    assert!(p.intensity(-Vec3::Z).max_element() > 0.0);
    let scene = mitsuba(
        r#"<shape type="rectangle"><emitter type="area">
            <texture type="bitmap" name="radiance"><string name="filename" value="glow.png"/></texture>
        </emitter></shape>"#,
    )
    .unwrap();
    let Light::Area(a) = &scene.lights[0] else {
        panic!()
    };
    assert!(a.radiance.is_textured());
    assert!(a.flux(&scene.objects[0].shape).min_element() > 0.0);
}

#[test]
fn bad_mitsuba_emitters_are_errors_at_their_element() {
    mitsuba_error(
        r#"<emitter type="envmap"/>"#,
        "<emitter",
        "scene/emitter",
        &["needs its image"],
    );
    mitsuba_error(
        r#"<emitter type="envmap">
            <string name="filename" value="no-such-sky.exr"/>
        </emitter>"#,
        "<string",
        "scene/emitter/string[@name='filename']",
        &["no-such-sky.exr"],
    );
    mitsuba_error(
        r#"<emitter type="envmap">
            <string name="filename" value="sky.exr"/>
            <float name="scale" value="-1"/>
        </emitter>"#,
        "<float",
        "scene/emitter/float[@name='scale']",
        &["at least 0"],
    );
    mitsuba_error(
        r#"<emitter type="envmap">
            <string name="filename" value="sky.exr"/>
            <transform name="to_world"><scale value="2"/></transform>
        </emitter>"#,
        "<transform",
        "scene/emitter/transform[@name='to_world']",
        &["rotation"],
    );
    mitsuba_error(
        r#"<emitter type="directional">
            <vector name="direction" x="0" y="0" z="0"/>
        </emitter>"#,
        "<vector",
        "scene/emitter/vector[@name='direction']",
        &["zero"],
    );
    mitsuba_error(
        r#"<emitter type="constant">
            <rgb name="radiance" value="1, -1, 1"/>
        </emitter>"#,
        "<rgb",
        "scene/emitter/rgb[@name='radiance']",
        &["at least 0"],
    );
    mitsuba_error(
        r#"<emitter type="sunsky"/>"#,
        "<emitter",
        "scene/emitter",
        &["not supported", "envmap"],
    );
}

/// A TOML scene with `lights`, read as a file in tests/reference/lights/.
fn toml(lights: &str) -> Result<Scene, SceneError> {
    let text = format!(
        "[camera]\nposition = [0.0, 0.0, 5.0]\nlook_at = [0.0, 0.0, 0.0]\n\n{lights}\n\
         [materials.white]\ntype = \"diffuse\"\n\n[[shapes]]\ntype = \"rectangle\"\n\
         material = \"white\"\nemission = \"glow.png\"\n"
    );
    scene_toml::parse(&text, Path::new("tests/reference/lights/test.toml"))
}

#[test]
fn toml_lights_of_every_kind_are_read() {
    let scene = toml(
        r#"
[[lights]]
type = "directional"
direction = [0.0, -2.0, 0.0]
irradiance = [2.0, 2.0, 2.0]

[[lights]]
type = "constant"

[[lights]]
type = "envmap"
file = "sky.exr"
scale = 0.5
rotate = [0.0, 30.0, 0.0]

[[lights]]
type = "projector"
position = [0.0, 1.0, 2.0]
look_at = [0.0, 1.0, -1.0]
fov = 30.0
file = "slide.png"
scale = 4.0
"#,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let [
        Light::Directional(d),
        Light::Constant(c),
        Light::Environment(e),
        Light::Projector(p),
        Light::Area(a),
    ] = &scene.lights[..]
    else {
        panic!(
            "{:?}",
            scene.lights.iter().map(Light::kind).collect::<Vec<_>>()
        )
    };
    close_v(d.direction, -Vec3::Y);
    assert_eq!(d.irradiance, Rgb::splat(2.0));
    assert_eq!(c.radiance, Rgb::ONE);
    assert_eq!(e.scale(), 0.5);
    // The same map as Mitsuba's `<rotate y="1" angle="30"/>`.
    let Light::Environment(m) = only_light(
        r#"<emitter type="envmap"><string name="filename" value="sky.exr"/>
           <float name="scale" value="0.5"/>
           <transform name="to_world"><rotate y="1" angle="30"/></transform></emitter>"#,
    ) else {
        panic!()
    };
    for dir in [Vec3::new(0.3, 0.5, -0.8), Vec3::new(-0.9, 0.1, 0.2)] {
        let dir = dir.normalize();
        assert!((e.radiance(dir) - m.radiance(dir)).abs().max_element() < 1e-5);
    }
    close_v(p.axis(), -Vec3::Z);
    assert!(a.radiance.is_textured());
}

#[track_caller]
fn toml_error(lights: &str, field: &str, words: &[&str]) {
    let e = match toml(lights) {
        Ok(_) => panic!("loaded: {lights}"),
        Err(e) => e,
    };
    assert_eq!(e.field, field, "field of: {e}");
    for w in words {
        assert!(e.message.contains(w), "`{w}` not in: {e}");
    }
}

#[test]
fn bad_toml_lights_are_errors_at_their_field() {
    toml_error(
        "[[lights]]\ntype = \"envmap\"\n",
        "lights[0].file",
        &["missing field `file`"],
    );
    toml_error(
        "[[lights]]\ntype = \"envmap\"\nfile = \"no-such-sky.exr\"\n",
        "lights[0].file",
        &["no-such-sky.exr"],
    );
    toml_error(
        "[[lights]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n",
        "lights[0].direction",
        &["non-zero"],
    );
    toml_error(
        "[[lights]]\ntype = \"constant\"\nradiance = [1.0, -1.0, 1.0]\n",
        "lights[0].radiance[1]",
        &["at least 0"],
    );
    toml_error(
        "[[lights]]\ntype = \"projector\"\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, -1.0]\n\
         fov = 30.0\nfile = \"slide.png\"\nirradiance = [1.0, 1.0, 1.0]\n",
        "lights[0].irradiance",
        &["not both"],
    );
    toml_error(
        "[[lights]]\ntype = \"envmap\"\nfile = \"sky.exr\"\nscale = -2.0\n",
        "lights[0].scale",
        &["at least 0"],
    );
    toml_error(
        "[[lights]]\ntype = \"sky\"\n",
        "lights[0].type",
        &["\"envmap\"", "\"directional\""],
    );
}

/// A missing environment map stops the render with exit code 2, naming the file and line, and
/// writes no image.
#[test]
fn a_missing_environment_map_exits_with_2() {
    let dir = std::env::temp_dir().join(format!("caustic-lights-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = crate::support::write_in(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<emitter type=\"envmap\">\n\
         <string name=\"filename\" value=\"missing.exr\"/>\n</emitter>\n</scene>\n",
    );
    let out = dir.join("out.exr");
    let run = crate::common::render_command(&scene, &out);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("scene.xml:4:"), "{stderr}");
    assert!(stderr.contains("missing.exr"), "{stderr}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).ok();
}
