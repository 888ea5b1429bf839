//! Participating media against physics: a slab's transmittance is Beer–Lambert's, seen by the
//! camera and along shadow rays; a non-absorbing medium under a uniform sky is a white
//! furnace (behind an index-matched boundary and inside glass); a fog ball and a glass ball of
//! murky water agree with Mitsuba 3's `volpath` (`tests/reference/media/`); bad media are
//! located errors.

use caustic::color::{Rgb, luminance};
use caustic::film::Image;
use caustic::io::image::read_exr;
use caustic::io::scene::load_scene;
use caustic::io::scene::toml::parse;
use caustic::render::RenderOptions;
use caustic::scene::Scene;
use std::path::Path;

fn toml(text: &str) -> Scene {
    parse(text, Path::new("media.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn render(scene: &Scene, passes: u32) -> Image {
    RenderOptions::new()
        .passes(passes)
        .render(scene)
        .unwrap()
        .image()
}

/// The mean of each channel over the pixels.
fn channel_means(image: &Image) -> Rgb {
    let sum: Rgb = image.pixels.iter().copied().sum();
    sum / image.pixels.len() as f32
}

/// The TOML of a slab `[-2, 2]² × [−d/2, d/2]` of the medium `ink` (`medium`: the body of
/// its table) behind null boundaries, between an orthographic camera and an emitting wall of
/// radiance 1.
fn back_lit_slab_text(medium: &str, d: f32) -> String {
    format!(
        r#"
[camera]
model = "orthographic"
view_height = 2.0
position = [0.0, 0.0, 5.0]
look_at = [0.0, 0.0, 0.0]
width = 32
height = 32
background = [0.0, 0.0, 0.0]

[render]
integrator = "vcm"
max_depth = 8
seed = 11

[materials.boundary]
type = "null"

[materials.black]
type = "diffuse"
reflectance = [0.0, 0.0, 0.0]

[media.ink]
{medium}

[[shapes]]
type = "box"
material = "boundary"
size = [4.0, 4.0, {d}]
interior = "ink"

[[shapes]]
type = "rectangle"
material = "black"
size = [8.0, 8.0, 1.0]
transform = {{ translate = [0.0, 0.0, -2.0] }}
emission = [1.0, 1.0, 1.0]
"#
    )
}

/// [`back_lit_slab_text`] of a purely absorbing medium (σt per channel, albedo 0).
fn back_lit_slab(sigma_t: [f32; 3], d: f32) -> Scene {
    let [r, g, b] = sigma_t;
    toml(&back_lit_slab_text(
        &format!("sigma_t = [{r}, {g}, {b}]\nalbedo = 0.0"),
        d,
    ))
}

#[test]
fn a_slab_seen_by_the_camera_transmits_exp_of_minus_sigma_t_d() {
    let (sigma, d) = ([0.4, 1.0, 2.5], 0.8);
    let scene = back_lit_slab(sigma, d);
    let passes = 16;
    let image = render(&scene, passes);
    let mean = channel_means(&image);
    let n = f64::from(image.width * image.height * passes);
    for c in 0..3 {
        let expected = (-f64::from(sigma[c] * d)).exp();
        // Free-flight sampling passes the slab with probability p (the channels' mean
        // transmittance) and weighs a pass by T_c / p: a Bernoulli estimate of T_c, whose
        // standard deviation over n samples is T_c sqrt((1 − p) / (p n)).
        let p = (0..3)
            .map(|k| (-f64::from(sigma[k] * d)).exp())
            .sum::<f64>()
            / 3.0;
        let sd = expected * ((1.0 - p) / (p * n)).sqrt();
        let got = f64::from(mean[c]);
        eprintln!("channel {c}: {got:.5} against exp(-σt d) = {expected:.5} (sd {sd:.5})");
        assert!(
            (got - expected).abs() < 4.0 * sd + 1e-4,
            "channel {c}: {got} against {expected}"
        );
    }
}

#[test]
fn shadow_rays_through_a_slab_carry_its_transmittance() {
    // A diffuse floor under a horizontal slab of absorbing medium (null boundaries), lit by
    // a directional light from straight above, seen from below the slab: the floor's radiance
    // is ρ E / π · exp(−σt d), exactly (one scattering: next-event estimation only), up to
    // the ray offsets off the boundaries (1e-4 of the largest coordinate, 3e-4 here: a
    // transmittance 0.05 % high at σt = 1.7).
    let (sigma, d, rho, e) = ([0.3f32, 0.9, 1.7], 0.5f32, 0.6f32, 2.0f32);
    let scene = toml(&format!(
        r#"
[camera]
position = [0.0, 2.0, 1.0]
look_at = [0.0, 0.0, 0.0]
fov = 30.0
width = 24
height = 24
background = [0.0, 0.0, 0.0]

[render]
integrator = "vcm"
max_depth = 1
seed = 5

[materials.boundary]
type = "null"

[materials.floor]
type = "diffuse"
reflectance = [{rho}, {rho}, {rho}]

[media.ink]
sigma_t = [{}, {}, {}]
albedo = 0.0

[[shapes]]
type = "box"
material = "boundary"
size = [40.0, {d}, 40.0]
transform = {{ translate = [0.0, 3.0, 0.0] }}
interior = "ink"

[[shapes]]
type = "rectangle"
material = "floor"
size = [30.0, 30.0, 1.0]
transform = {{ rotate = [-90.0, 0.0, 0.0] }}

[[lights]]
type = "directional"
direction = [0.0, -1.0, 0.0]
irradiance = [{e}, {e}, {e}]
"#,
        sigma[0], sigma[1], sigma[2]
    ));
    let image = render(&scene, 2);
    let mean = channel_means(&image);
    for c in 0..3 {
        let expected = rho * e / std::f32::consts::PI * (-sigma[c] * d).exp();
        eprintln!(
            "channel {c}: mean {} against {expected}, ratio {}",
            mean[c],
            mean[c] / expected
        );
    }
    for (i, p) in image.pixels.iter().enumerate() {
        for c in 0..3 {
            let expected = rho * e / std::f32::consts::PI * (-sigma[c] * d).exp();
            assert!(
                (p[c] - expected).abs() < 1e-3 * expected,
                "pixel {i} channel {c}: {} against {expected}",
                p[c]
            );
        }
    }
}

/// A ball of radius 1 of a scattering, non-absorbing medium under a uniform sky of radiance
/// 1, bounded by `boundary` (a material table), seen from outside.
fn furnace(boundary: &str) -> Scene {
    toml(&format!(
        r#"
[camera]
position = [0.0, 0.0, 3.5]
look_at = [0.0, 0.0, 0.0]
fov = 40.0
width = 24
height = 24

[render]
integrator = "vcm"
max_depth = 64
seed = 7

[materials.boundary]
{boundary}

[media.cloud]
sigma_t = [1.0, 1.5, 2.5]
albedo = 1.0
phase = "hg"
g = 0.6

[[shapes]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 1.0
material = "boundary"
interior = "cloud"

[[lights]]
type = "constant"
radiance = [1.0, 1.0, 1.0]
"#
    ))
}

/// Asserts that every channel's image mean is 1 within `tolerance`, and every 4×4 block's
/// luminance within `block_tolerance`.
fn assert_white(image: &Image, tolerance: f32, block_tolerance: f32) {
    let mean = channel_means(image);
    eprintln!("furnace mean {mean}");
    for c in 0..3 {
        assert!((mean[c] - 1.0).abs() < tolerance, "channel {c}: {mean}");
    }
    let (w, h) = (image.width as usize, image.height as usize);
    for by in 0..h / 4 {
        for bx in 0..w / 4 {
            let mut sum = 0.0;
            for y in 0..4 {
                for x in 0..4 {
                    sum += luminance(image.pixels[(by * 4 + y) * w + bx * 4 + x]);
                }
            }
            let block = sum / 16.0;
            assert!(
                (block - 1.0).abs() < block_tolerance,
                "block ({bx}, {by}): {block}"
            );
        }
    }
}

#[test]
fn a_non_absorbing_medium_behind_a_null_boundary_is_a_white_furnace() {
    let image = render(&furnace("type = \"null\""), 32);
    assert_white(&image, 0.01, 0.05);
}

#[test]
fn a_non_absorbing_medium_inside_glass_is_a_white_furnace() {
    // Glass neither absorbs nor emits, and radiance's η² compression entering is undone
    // leaving: the sky seen through the ball, and the cloud inside it, are still 1.
    let image = render(&furnace("type = \"dielectric\"\nint_ior = 1.5"), 64);
    assert_white(&image, 0.015, 0.08);
}

#[test]
fn an_absorbing_medium_darkens_the_furnace() {
    // The furnace test can fail: an albedo below 1 loses light.
    let mut scene = furnace("type = \"null\"");
    let caustic::medium::Medium::Homogeneous(m) = &mut scene.media[0] else {
        panic!("a homogeneous medium");
    };
    m.albedo = Rgb::splat(0.9);
    let mean = channel_means(&render(&scene, 8));
    assert!(mean.max_element() < 0.97, "{mean}");
}

/// The relative RMSE of the luminances of `a` against `b` over 4×4 block means.
fn block_relative_rmse(a: &Image, b: &Image) -> f64 {
    let (w, h) = (a.width as usize, a.height as usize);
    let lum = |img: &Image, bx: usize, by: usize| {
        let mut sum = 0.0f64;
        for y in 0..4 {
            for x in 0..4 {
                sum += f64::from(luminance(img.pixels[(by * 4 + y) * w + bx * 4 + x]));
            }
        }
        sum / 16.0
    };
    let (mut num, mut count) = (0.0, 0usize);
    for by in 0..h / 4 {
        for bx in 0..w / 4 {
            let r = lum(b, bx, by);
            if r > 0.0 {
                let d = (lum(a, bx, by) - r) / r;
                num += d * d;
                count += 1;
            }
        }
    }
    (num / count as f64).sqrt()
}

/// Renders `tests/reference/media/NAME.xml` in two independent halves of `passes` passes
/// and compares it with Mitsuba's image: each channel's mean within 1 %, and the relative RMSE
/// of 4×4 block means within the two renders' noise + 3 %.
fn agrees_with_mitsuba(name: &str, passes: u32) {
    let dir = Path::new("tests/reference/media");
    let scene = load_scene(&dir.join(format!("{name}.xml"))).unwrap();
    assert_eq!(scene.settings.integrator, caustic::scene::Integrator::Vcm);
    let reference = read_exr(&dir.join(format!("{name}.exr"))).unwrap();
    let text = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let reference_block_noise = json["relative_rmse_noise_4x4_blocks"].as_f64().unwrap();
    // Two independent halves of caustic's render measure its own noise.
    let mut a_scene = scene.clone();
    a_scene.settings.seed = 1;
    let mut b_scene = scene.clone();
    b_scene.settings.seed = 2;
    let a = render(&a_scene, passes);
    let b = render(&b_scene, passes);
    let mut image = a.clone();
    for (p, q) in image.pixels.iter_mut().zip(&b.pixels) {
        *p = (*p + *q) * 0.5;
    }
    let own_noise = block_relative_rmse(&a, &b) / 2.0;
    let mean = channel_means(&image);
    let ref_mean = channel_means(&reference);
    for c in 0..3 {
        let ratio = mean[c] / ref_mean[c];
        eprintln!(
            "{name} channel {c}: mean {} against Mitsuba's {}, ratio {ratio:.4}",
            mean[c], ref_mean[c]
        );
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "{name} channel {c}: ratio {ratio}"
        );
    }
    let error = block_relative_rmse(&image, &reference);
    let allowed = (reference_block_noise.powi(2) + own_noise.powi(2)).sqrt() + 0.03;
    eprintln!(
        "{name} 4x4 blocks: relative RMSE {error:.4} (Mitsuba's noise {reference_block_noise:.4}, \
         caustic's {own_noise:.4}; allowed {allowed:.4})"
    );
    assert!(error < allowed, "{name}: {error} > {allowed}");
}

#[test]
fn fog_and_murky_water_agree_with_mitsuba_volpath() {
    agrees_with_mitsuba("fog_spheres", 64);
}

/// Open: caustic renders this smoke grid 7 % darker than Mitsuba inside the cube (2 % over
/// the image), though its constant grids render as its homogeneous media and as Mitsuba's
/// constant grids (within 0.6 %), its grid lookup equals Mitsuba's `eval` at random points,
/// and no permutation of the grid's axes matches; see docs/media.md.
#[test]
#[ignore = "open: a spatially varying grid renders 7 % darker than Mitsuba's (docs/media.md)"]
fn a_smoke_grid_agrees_with_mitsuba_volpath() {
    agrees_with_mitsuba("smoke_cube", 64);
}

#[test]
fn bad_media_are_located_errors() {
    let base = "[camera]\nposition = [0.0, 0.0, 5.0]\nlook_at = [0.0, 0.0, 0.0]\n";
    let cases = [
        (
            "[media.fog]\nsigma_t = -1.0\n",
            5,
            "media.fog.sigma_t",
            "at least 0",
        ),
        (
            "[media.fog]\nsigma_t = [1.0, nan, 1.0]\n",
            5,
            "media.fog.sigma_t[1]",
            "finite",
        ),
        (
            "[media.fog]\nalbedo = 1.5\n",
            5,
            "media.fog.albedo",
            "[0, 1]",
        ),
        (
            "[media.fog]\nsigma_s = 1.0\nalbedo = 0.5\n",
            6,
            "media.fog.albedo",
            "not both",
        ),
        (
            "[media.fog]\nphase = \"hg\"\ng = 1.0\n",
            6,
            "media.fog.g",
            "(-1, 1)",
        ),
        (
            "[media.fog]\nphase = \"rayleigh\"\n",
            5,
            "media.fog.phase",
            "unknown phase",
        ),
        (
            "[media.fog]\ndensity = 1.0\n",
            5,
            "media.fog.density",
            "unknown field",
        ),
        (
            "[materials.m]\ntype = \"null\"\n[[shapes]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"m\"\ninterior = \"smoke\"\n",
            11,
            "shapes[0].interior",
            "no medium named",
        ),
        (
            "[render]\nintegrator = \"progressive\"\n[media.fog]\n",
            5,
            "render.integrator",
            "only the \"vcm\"",
        ),
    ];
    for (rest, line, field, words) in cases {
        let text = format!("{base}{rest}");
        let e = parse(&text, Path::new("bad.toml")).expect_err(rest);
        eprintln!("{e}");
        assert_eq!((e.line, e.field.as_str()), (line, field), "{e}");
        assert!(e.message.contains(words), "`{words}` not in {e}");
    }
}

#[test]
fn bad_mitsuba_media_are_located_errors() {
    let scene = |medium: &str| {
        format!(
            r#"<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
{medium}
</scene>"#
        )
    };
    let cases = [
        (
            r#"<medium type="homogeneous" id="m"><float name="sigma_t" value="-2"/></medium>"#,
            "at least 0",
        ),
        (
            r#"<medium type="homogeneous" id="m"><rgb name="albedo" value="0.5, 1.5, 0.5"/></medium>"#,
            "[0, 1]",
        ),
        (
            r#"<medium type="homogeneous" id="m"><phase type="hg"><float name="g" value="-1"/></phase></medium>"#,
            "(-1, 1)",
        ),
        (
            r#"<medium type="homogeneous" id="m"><volume name="albedo" type="constvolume"/></medium>"#,
            "use a \"heterogeneous\" medium",
        ),
        (
            r#"<shape type="sphere"><bsdf type="null"/><medium type="homogeneous" name="inside"/></shape>"#,
            "\"interior\" or \"exterior\"",
        ),
    ];
    for (medium, words) in cases {
        let text = scene(medium);
        let e = caustic::io::scene::mitsuba::parse(&text, Path::new("bad.xml")).expect_err(medium);
        eprintln!("{e}");
        assert_eq!(e.line, 3, "{e}");
        assert!(e.message.contains(words), "`{words}` not in {e}");
    }
}

#[test]
fn mitsuba_media_attach_to_shapes_and_the_sensor() {
    let text = r#"<scene version="3.0.0">
<medium type="homogeneous" id="air"><float name="sigma_t" value="0.1"/></medium>
<sensor type="perspective"><ref name="exterior" id="air"/><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<shape type="sphere"><bsdf type="null"/>
  <medium type="homogeneous" name="interior"><rgb name="sigma_t" value="0.2, 0.4, 0.6"/><float name="scale" value="10"/><phase type="hg"><float name="g" value="0.3"/></phase></medium>
  <ref name="exterior" id="air"/>
</shape>
</scene>"#;
    let scene = caustic::io::scene::mitsuba::parse(text, Path::new("m.xml")).unwrap();
    assert_eq!(scene.media.len(), 2);
    assert_eq!(scene.camera_medium, Some(0));
    assert_eq!(scene.objects[0].media.interior, Some(1));
    assert_eq!(scene.objects[0].media.exterior, Some(0));
    let caustic::medium::Medium::Homogeneous(m) = &scene.media[1] else {
        panic!("a homogeneous medium");
    };
    assert!((m.sigma_t - Rgb::new(2.0, 4.0, 6.0)).abs().max_element() < 1e-5);
    assert_eq!(m.albedo, Rgb::splat(0.75));
    assert_eq!(scene.settings.integrator, caustic::scene::Integrator::Vcm);
}

#[test]
fn mitsuba_0_6_media_read_as_0_6_reads_them() {
    // 0.6's `sigmaS`, `sigmaA` and `density` (a factor on both), on a shape and on the
    // sensor, with its `hg` phase function.
    let text = r#"<scene version="0.6.0">
<integrator type="volpath"><integer name="maxDepth" value="8"/></integrator>
<medium type="homogeneous" id="air"><rgb name="sigmaS" value="0.02"/><rgb name="sigmaA" value="0.01"/></medium>
<sensor type="perspective"><ref name="exterior" id="air"/><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<shape type="sphere"><bsdf type="dielectric"/>
  <medium type="homogeneous" name="interior"><rgb name="sigmaS" value="0.5, 0.25, 0.1"/><rgb name="sigmaA" value="0.1"/><float name="density" value="4"/><phase type="hg"><float name="g" value="0.7"/></phase></medium>
</shape>
</scene>"#;
    let scene = caustic::io::scene::mitsuba::parse(text, Path::new("old.xml")).unwrap();
    assert_eq!(scene.camera_medium, Some(0));
    let inside = scene.objects[0].media.interior.unwrap() as usize;
    let caustic::medium::Medium::Homogeneous(m) = &scene.media[inside] else {
        panic!("a homogeneous medium");
    };
    let sigma_s = Rgb::new(0.5, 0.25, 0.1) * 4.0;
    let sigma_t = sigma_s + Rgb::splat(0.4);
    assert!(
        (m.sigma_t - sigma_t).abs().max_element() < 1e-5,
        "{}",
        m.sigma_t
    );
    assert!((m.sigma_s() - sigma_s).abs().max_element() < 1e-5);
    assert_eq!(
        m.phase,
        caustic::medium::PhaseFunction::HenyeyGreenstein(caustic::medium::HenyeyGreenstein::new(
            0.7
        ))
    );
}

/// A folder of its own under the system's temporary one, for scene files a test writes.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("caustic-media-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The mean of each channel, and the standard deviation of that mean (from the spread of
/// the pixels, which all see the same thing).
fn mean_and_error(image: &Image) -> (Rgb, Rgb) {
    let n = image.pixels.len() as f32;
    let mean = channel_means(image);
    let var = image
        .pixels
        .iter()
        .map(|p| (*p - mean) * (*p - mean))
        .sum::<Rgb>()
        / (n - 1.0);
    (mean, (var / n).powf(0.5))
}

#[test]
fn a_grid_medium_is_tracked_to_the_analytic_transmittance() {
    // The back-lit slab again, its medium a heterogeneous one whose grid (a .vol file on the
    // slab's box) holds the same extinction in every voxel: delta tracking for the camera
    // paths and ratio tracking for the shadow rays must give exp(−σt d).
    let dir = scratch("grid");
    let (sigma, d) = ([0.4f32, 1.0, 2.5], 0.8f32);
    let bounds = caustic::geometry::Aabb {
        min: caustic::geometry::Vec3::new(-2.0, -2.0, -d / 2.0),
        max: caustic::geometry::Vec3::new(2.0, 2.0, d / 2.0),
    };
    let data: Vec<f32> = (0..4 * 4 * 4).flat_map(|_| sigma).collect();
    let bytes = caustic::medium::grid::write_vol([4, 4, 4], 3, bounds, &data);
    crate::support::write_in(&dir, "ink.vol", bytes);
    let scene_text = back_lit_slab_text(
        "type = \"heterogeneous\"\nsigma_t = \"ink.vol\"\nalbedo = 0.0",
        d,
    );
    let path = crate::support::write_in(&dir, "slab.toml", &scene_text);
    let scene = load_scene(&path).unwrap();
    assert!(matches!(
        scene.media[0],
        caustic::medium::Medium::Heterogeneous(_)
    ));
    let (mean, error) = mean_and_error(&render(&scene, 32));
    for c in 0..3 {
        let expected = (-sigma[c] * d).exp();
        eprintln!(
            "channel {c}: {} ± {} against exp(-σt d) = {expected}",
            mean[c], error[c]
        );
        assert!(
            (mean[c] - expected).abs() < 4.0 * error[c] + 1e-4,
            "channel {c}"
        );
    }
    // A .vol whose header disagrees with its size is an error at the field that names it.
    let mut bytes = std::fs::read(dir.join("ink.vol")).unwrap();
    bytes.truncate(bytes.len() - 4);
    crate::support::write_in(&dir, "ink.vol", bytes);
    let e = load_scene(&path).unwrap_err().to_string();
    eprintln!("{e}");
    let line = 1 + scene_text
        .lines()
        .position(|l| l == "sigma_t = \"ink.vol\"")
        .unwrap();
    assert!(
        e.contains(&format!("slab.toml:{line}:"))
            && e.contains("media.ink.sigma_t")
            && e.contains("but the file has"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mitsuba_gridvolume_is_read_and_a_bad_one_is_a_located_error() {
    let dir = scratch("mitsuba-grid");
    let unit = caustic::geometry::Aabb {
        min: caustic::geometry::Vec3::ZERO,
        max: caustic::geometry::Vec3::ONE,
    };
    let data: Vec<f32> = (0..8).map(|i| i as f32).collect();
    crate::support::write_in(
        &dir,
        "smoke.vol",
        caustic::medium::grid::write_vol([2, 2, 2], 1, unit, &data),
    );
    let scene = |file: &str| {
        format!(
            r#"<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
<medium type="heterogeneous" id="smoke">
  <volume name="sigma_t" type="gridvolume"><string name="filename" value="{file}"/><transform name="to_world"><scale value="2"/></transform></volume>
  <volume name="albedo" type="constvolume"><rgb name="value" value="0.9, 0.8, 0.7"/></volume>
  <float name="scale" value="3"/>
</medium>
<shape type="cube"><bsdf type="null"/><ref name="interior" id="smoke"/></shape>
</scene>"#
        )
    };
    let path = crate::support::write_in(&dir, "smoke.xml", scene("smoke.vol"));
    let s = load_scene(&path).unwrap();
    let caustic::medium::Medium::Heterogeneous(m) = &s.media[0] else {
        panic!("a heterogeneous medium");
    };
    // The largest voxel (7) times the scale (3).
    assert_eq!(m.majorant(), 21.0);
    // The grid spans [0, 2]³: its last voxel's centre is at 1.5.
    let p = caustic::geometry::Vec3::splat(1.5);
    assert_eq!(m.sigma_t.eval(p), Rgb::splat(7.0));
    assert_eq!(m.albedo.eval(p), Rgb::new(0.9, 0.8, 0.7));
    crate::support::write_in(
        &dir,
        "short.vol",
        &caustic::medium::grid::write_vol([2, 2, 2], 1, unit, &data)[..70],
    );
    std::fs::write(&path, scene("short.vol")).unwrap();
    let e = load_scene(&path).unwrap_err().to_string();
    eprintln!("{e}");
    assert!(
        e.contains("smoke.xml:4:") && e.contains("but the file has 70 bytes"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `volume` layer: what the fog scatters towards the camera at the first scattering the
/// camera path meets. In the furnace's cloud behind a null boundary, every path either leaves
/// to the sky without scattering (`emission`) or scatters in the cloud first (`volume`): no
/// storing surface is there, so the surface layers stay black, the six light layers sum to the
/// image, and the cloud's light is in `volume`.
#[test]
fn the_volume_layer_holds_the_light_the_fog_scatters() {
    use caustic::film::{LayerKind, LayerPixels};
    let mut scene = furnace("type = \"null\"");
    scene.settings.layers = LayerKind::ALL.to_vec();
    let rendered = RenderOptions::new().passes(4).render(&scene).unwrap();
    let image = rendered.image();
    let layers = rendered.layers();
    let rgb = |name: &str| match &layers.iter().find(|l| l.name == name).unwrap().pixels {
        LayerPixels::Rgb(v) => v.clone(),
        LayerPixels::Y(_) => panic!("{name} is RGB"),
    };
    let light = [
        "direct", "caustic", "indirect", "specular", "emission", "volume",
    ]
    .map(rgb);
    for (i, pixel) in image.pixels.iter().enumerate() {
        let sum: Rgb = light.iter().map(|l| l[i]).sum();
        assert!(
            (sum - *pixel).abs().max_element() <= 1e-5 * pixel.max_element().max(1.0),
            "pixel {i}: layers {sum} vs image {pixel}"
        );
    }
    let total = |layer: &[Rgb]| layer.iter().map(|p| f64::from(luminance(*p))).sum::<f64>();
    let image_total = total(&image.pixels);
    for (name, layer) in ["direct", "indirect", "specular"]
        .iter()
        .zip([&light[0], &light[2], &light[3]])
    {
        assert_eq!(total(layer), 0.0, "{name}: no storing surface in the scene");
    }
    let volume = total(&light[5]);
    // The cloud covers about half the image and scatters most of what crosses it (optical
    // depth 2 to 5 through its middle).
    assert!(
        volume > 0.25 * image_total,
        "volume {volume} of {image_total}"
    );
    // The centre pixel looks through the cloud's middle: nearly all of it is scattered light.
    let centre = 12 * 24 + 12;
    assert!(
        luminance(light[5][centre]) > 0.8 * luminance(image.pixels[centre]),
        "centre: volume {} of {}",
        light[5][centre],
        image.pixels[centre]
    );
}
