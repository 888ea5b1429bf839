//! The combined integrator (`vcm`) in spectral mode (docs/spectral.md): without dispersion it
//! renders the RGB mode's image within noise and the white furnace's one; a prism bends each
//! pass's hero wavelength to where Snell's law sends it, red least; white light through a
//! lossless dispersive slab comes out white; and the passes, each with its own wavelengths,
//! do not depend on the thread count or on how they are split into parts.

use crate::spectral::{APEX_DEGREES, INCIDENCE_DEGREES, SCREEN_X, dir2, prism_scene};
use caustic::color::{Rgb, luminance};
use caustic::compare::compare;
use caustic::film::Image;
use caustic::geometry::{Frame, Vec3};
use caustic::integrator::vcm::band::pass_wavelengths;
use caustic::light::Light;
use caustic::light::SpotLight;
use caustic::render::RenderOptions;
use caustic::scene::{Integrator, Scene};
use caustic::spectrum::ior::Ior;

/// `scene` over `passes` passes (its own seed).
fn render(scene: &Scene, passes: u32) -> Image {
    RenderOptions::new()
        .passes(passes)
        .render(scene)
        .unwrap()
        .image()
}

/// The mean of each channel over the image.
fn channel_means(image: &Image) -> Rgb {
    image.pixels.iter().fold(Rgb::ZERO, |s, p| s + *p) / image.pixels.len() as f32
}

#[test]
fn without_dispersion_spectral_vcm_renders_the_rgb_image_within_noise() {
    // The area-lit room of `vcm.rs` with its red walls and ball (upsampled reflectances) and a
    // glass ball of one index. 256 passes: the passes' wavelengths leave a colour cast over
    // the whole image that falls as 1/passes (docs/spectral.md), about 1 % at 64 passes.
    let mut scene = crate::vcm::room(true);
    let passes = 256;
    let rgb_a = render(&scene, passes);
    let mut other_seed = scene.clone();
    other_seed.settings.seed = 11;
    let rgb_b = render(&other_seed, passes);
    scene.settings.spectral = true;
    let spectral = render(&scene, passes);
    let (m_rgb, m_spectral) = (channel_means(&rgb_a), channel_means(&spectral));
    let rgb_noise = compare(&rgb_b, &rgb_a, None, 0.0).relative_rmse;
    let spectral_error = compare(&spectral, &rgb_a, None, 0.0).relative_rmse;
    eprintln!(
        "means: RGB {m_rgb}, spectral {m_spectral}; relative RMSE against the RGB render: \
         another RGB seed {rgb_noise:.4}, spectral {spectral_error:.4}"
    );
    // The means within 1.5 % per channel (the red channel carries the upsampled red walls).
    for c in 0..3 {
        let ratio = m_spectral[c] / m_rgb[c];
        assert!((ratio - 1.0).abs() < 0.015, "channel {c}: ratio {ratio}");
    }
    // Per pixel, the spectral render differs from the RGB one as little as another RGB render
    // does, within a quarter more (the passes' wavelengths add a little colour noise).
    assert!(
        spectral_error < 1.25 * rgb_noise,
        "spectral {spectral_error} against RGB noise {rgb_noise}"
    );
}

#[test]
fn the_white_furnace_integrates_to_one_in_spectral_mode() {
    let mut scene = crate::vcm::furnace();
    scene.settings.spectral = true;
    for (techniques, passes, tolerance) in
        [("all", 32, 0.01), ("nee,bpt", 32, 0.01), ("lt", 128, 0.02)]
    {
        let mean = crate::vcm::mean_with(&scene, techniques, passes);
        crate::vcm::assert_close(techniques, mean, 1.0, tolerance);
    }
    // And white: the grey walls under the white light, each channel within 1 %.
    let means = channel_means(&render(&scene, 32));
    assert!((means - Rgb::ONE).abs().max_element() < 0.01, "{means}");
}

/// `prism_scene`'s prism lit by a narrow spot along the ray `snell_landing` follows, seen by
/// a pinhole camera facing the screen: 1/128 of a unit a pixel on the screen.
fn prism_in_vcm() -> Scene {
    let mut scene = prism_scene();
    let h = 0.5 / (APEX_DEGREES.to_radians() * 0.5).tan();
    let entry = (Vec3::new(-0.5, 0.0, 0.0) + Vec3::new(0.0, h, 0.0)) * 0.5;
    let dir = dir2(-APEX_DEGREES / 2.0 + INCIDENCE_DEGREES);
    let cone = 0.2f32.to_radians();
    scene.lights = vec![Light::Spot(SpotLight {
        position: entry - dir * 2.0,
        frame: Frame::from_normal(dir),
        intensity: Rgb::splat(1.0),
        cutoff: cone,
        beam_width: cone,
        texture: None,
    })];
    // Between the extreme landings (360 and 830 nm), 2 units of screen in 256 pixels.
    let sf11 = Ior::glass("sf11").unwrap();
    let middle = 0.5
        * (crate::spectral::snell_landing(sf11.at(360.0)).0
            + crate::spectral::snell_landing(sf11.at(830.0)).0);
    let distance = 3.0;
    scene.camera = caustic::camera::Camera::pinhole(
        Vec3::new(SCREEN_X - distance, middle, 0.0),
        Vec3::new(SCREEN_X, middle, 0.0),
        Vec3::Y,
        2.0 * (1.0f32 / distance).atan().to_degrees(),
        256,
        256,
    );
    scene.settings.integrator = Integrator::Vcm;
    scene.settings.spectral = true;
    scene.settings.photons_per_pass = Some(20_000);
    scene.settings.initial_radius = Some(0.01);
    scene.settings.max_depth = 4;
    scene
}

#[test]
fn a_prism_bends_each_pass_s_hero_by_snells_law_and_red_least() {
    let scene = prism_in_vcm();
    let sf11 = Ior::glass("sf11").unwrap();
    let rays = scene.camera.rays();
    let passes = 8;
    // Per pass: its hero, where its spot's light lands in the image (its luminance
    // centroid) and where Snell's law for the hero's index puts the central ray.
    let mut landings = Vec::new();
    for pass in 0..passes {
        let lambda = pass_wavelengths(&scene, pass).hero();
        let (y, deviation) = crate::spectral::snell_landing(sf11.at(lambda));
        let expected = rays
            .connect(Vec3::new(SCREEN_X, y, 0.0), 0.0)
            .expect("the screen point is in view");
        let image = RenderOptions::new()
            .passes(passes)
            .pass_range(pass..pass + 1)
            .render(&scene)
            .unwrap()
            .image();
        let (mut sum, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
        for py in 0..image.height {
            for px in 0..image.width {
                let w = f64::from(luminance(image.get(px, py)).max(0.0));
                sum += w;
                sx += w * (f64::from(px) + 0.5);
                sy += w * (f64::from(py) + 0.5);
            }
        }
        assert!(sum > 0.0, "pass {pass} ({lambda} nm) lit the screen");
        let (cx, cy) = ((sx / sum) as f32, (sy / sum) as f32);
        eprintln!(
            "pass {pass}: hero {lambda:.1} nm, n = {:.5}, deviation {deviation:.3}°, spot at \
             ({cx:.2}, {cy:.2}), Snell's law ({:.2}, {:.2})",
            sf11.at(lambda),
            expected.x,
            expected.y
        );
        assert!(
            (cy - expected.y).abs() < 1.0 && (cx - expected.x).abs() < 1.0,
            "{lambda} nm: the spot at ({cx}, {cy}), Snell's law says ({}, {})",
            expected.x,
            expected.y
        );
        landings.push((lambda, deviation, cy));
    }
    // Longer wavelengths deviate less and land higher on the screen (smaller image rows), each
    // more than a pixel from the next; the heroes span the visible range.
    landings.sort_by(|a, b| a.0.total_cmp(&b.0));
    for pair in landings.windows(2) {
        let ((l0, d0, y0), (l1, d1, y1)) = (pair[0], pair[1]);
        assert!(d1 < d0, "{l1} nm deviates less than {l0} nm");
        if l1 - l0 > 10.0 {
            assert!(
                y1 < y0 - 1.0,
                "{l1} nm lands above {l0} nm: rows {y1}, {y0}"
            );
        }
    }
    assert!(landings[0].0 < 500.0 && landings[passes as usize - 1].0 > 600.0);
}

#[test]
fn white_light_through_a_lossless_dispersive_slab_comes_out_white_in_vcm() {
    // A point light over a tilted lossless SF11 slab over a white floor: the floor under the
    // slab is lit through it (light tracing and merging, the hero alone after the slab), the
    // rest directly (all four wavelengths).
    let mut scene = crate::spectral::slab_scene(Ior::glass("sf11").unwrap(), 0);
    scene.settings.integrator = Integrator::Vcm;
    scene.settings.max_depth = 6;
    let passes = 64;
    let rgb = channel_means(&render(&scene, passes));
    scene.settings.spectral = true;
    let spectral = channel_means(&render(&scene, passes));
    eprintln!("image means: RGB {rgb}, spectral {spectral}");
    assert!(rgb.y > 0.0 && (rgb.x - rgb.y).abs() < 1e-3 * rgb.y);
    // Each channel within 1 % of the RGB render's (whose one index is SF11's at 550 nm).
    for c in 0..3 {
        let ratio = spectral[c] / rgb[c];
        assert!((ratio - 1.0).abs() < 0.01, "channel {c}: ratio {ratio}");
    }
}

#[test]
fn spectral_vcm_passes_do_not_depend_on_threads_or_on_the_split_into_parts() {
    let mut scene = crate::vcm::room(true);
    scene.settings.spectral = true;
    let (one, two) = crate::common::two_passes_on_one_and_two_threads(&scene);
    assert_eq!(one.image().pixels, two.image().pixels);
    // The passes differ in their wavelengths.
    assert_ne!(pass_wavelengths(&scene, 0), pass_wavelengths(&scene, 1));
    // Passes 0..4 are the mean of passes 0..1 and 1..4, as `caustic merge` adds them.
    let range = |r: std::ops::Range<u32>| {
        RenderOptions::new()
            .passes(4)
            .pass_range(r)
            .render(&scene)
            .unwrap()
            .image()
    };
    let (whole, first, rest) = (range(0..4), range(0..1), range(1..4));
    for ((w, a), b) in whole.pixels.iter().zip(&first.pixels).zip(&rest.pixels) {
        let merged = (*a + *b * 3.0) / 4.0;
        assert!(
            (merged - *w).abs().max_element() <= 2e-6 * w.abs().max_element() + 1e-12,
            "{merged} against {w}"
        );
    }
    // The same through the command line: parts rendered with --pass-range, merged.
    let dir = crate::support::fresh_dir("spectral-vcm-parts");
    let part = |name: &str, range: &str| {
        let out = dir.join(name);
        let mut args = vec!["render", "seed-spheres-pbr", "-o", out.to_str().unwrap()];
        args.extend_from_slice(crate::support::SMALL);
        args.extend_from_slice(&[
            "--integrator",
            "vcm",
            "--spectral",
            "--passes",
            "4",
            "--pass-range",
            range,
        ]);
        crate::support::caustic_succeeds(&args);
        out
    };
    let whole = part("whole.exr", "0..4");
    let parts = [part("a.exr", "0..1"), part("b.exr", "1..4")];
    let merged = dir.join("merged.exr");
    crate::support::caustic_succeeds(&[
        "merge",
        parts[0].to_str().unwrap(),
        parts[1].to_str().unwrap(),
        "-o",
        merged.to_str().unwrap(),
    ]);
    let (_, whole) = caustic::io::part::read_part(&whole).unwrap();
    let (_, merged) = caustic::io::part::read_part(&merged).unwrap();
    for (a, b) in merged.mean.pixels.iter().zip(&whole.mean.pixels) {
        assert!(
            (*a - *b).abs().max_element()
                <= 2e-6 * a.abs().max_element().max(b.abs().max_element()) + 1e-12,
            "{a} against {b}"
        );
    }
}

#[test]
fn spectral_vcm_is_refused_in_media_and_other_integrators_name_where_it_is_built() {
    let mut scene = crate::vcm::room(false);
    scene.settings.spectral = true;
    assert!(scene.check_spectral().is_ok());
    scene.settings.integrator = Integrator::Progressive;
    let e = scene.check_spectral().unwrap_err();
    assert!(e.contains("whitted and vcm"), "{e}");
    let builtin = caustic::scenes::find("volumetric-caustic").unwrap();
    let path = std::path::Path::new("volumetric-caustic.toml");
    let mut media = caustic::io::scene::toml::parse(builtin.source, path).unwrap();
    assert!(media.has_media());
    media.settings.integrator = Integrator::Vcm;
    media.settings.spectral = true;
    let e = media.check_spectral().unwrap_err();
    assert!(e.contains("participating media"), "{e}");
}

/// An area light over a ball of SF11 over a white floor, the camera looking through the ball
/// at the floor: most pixels see the floor's caustic through the glass, a path whose light
/// half and camera half both pass the dispersive ball.
fn ball_seen_through(techniques: &str) -> Scene {
    let text = r#"
[camera]
position = [0.0, 3.2, 2.2]
look_at = [0.0, 0.8, 0.0]
up = [0.0, 1.0, 0.0]
fov = 32.0
width = 32
height = 24
background = [0.0, 0.0, 0.0]

[render]
integrator = "vcm"
max_depth = 8
seed = 5

[materials.floor]
type = "diffuse"
reflectance = [0.8, 0.8, 0.8]

[materials.flint]
type = "dielectric"
int_ior = "sf11"

[materials.lamp]
type = "diffuse"
reflectance = [0.0, 0.0, 0.0]

[[shapes]]
type = "rectangle"
material = "floor"
size = [8.0, 8.0, 1.0]
transform = { rotate = [-90.0, 0.0, 0.0] }

[[shapes]]
type = "sphere"
center = [0.0, 1.0, 0.0]
radius = 0.8
material = "flint"

[[shapes]]
type = "rectangle"
material = "lamp"
size = [1.0, 1.0, 1.0]
transform = { rotate = [90.0, 0.0, 0.0], translate = [0.3, 4.0, 0.2] }
emission = [20.0, 20.0, 20.0]
"#;
    let mut scene =
        caustic::io::scene::toml::parse(text, std::path::Path::new("ball.toml")).unwrap();
    // (A TOML scene's `spectral = true` is still the Whitted mode's alone: docs/spectral.md.)
    scene.settings.spectral = true;
    scene.settings.techniques = caustic::scene::Techniques::parse(techniques).unwrap();
    scene
}

#[test]
fn joined_paths_whose_halves_both_kept_their_hero_count_it_once() {
    // Merging and connections join a camera path that passed the ball to a light path that
    // did: both halves carry the hero alone, times four each, and the join counts the four
    // once. Path tracing with next-event estimation and light tracing never join two halves;
    // with every technique on, the joins take most of the caustic seen through the ball, so a
    // join that counted the factor twice (or not at all) would move the mean far off.
    let passes = 128;
    let without_joins = luminance(channel_means(&render(
        &ball_seen_through("pt,nee,lt"),
        passes,
    )));
    let all = luminance(channel_means(&render(&ball_seen_through("all"), passes)));
    let merges = luminance(channel_means(&render(&ball_seen_through("vm"), passes)));
    eprintln!(
        "image mean: without joins {without_joins:.5}, every technique {all:.5}; merging alone \
         {merges:.5}"
    );
    // Merging alone (weighted as within all techniques) carries a share of the image (8.6 %
    // when written), so a join counted wrongly shows in the mean.
    assert!(merges > 0.05 * all, "{merges} of {all}");
    let ratio = all / without_joins;
    assert!(
        (ratio - 1.0).abs() < 0.03,
        "every technique against no joins: {ratio}"
    );
}

/// caustic's spectral `vcm` against Mitsuba 3's spectral variant (`llvm_ad_spectral`
/// `ptracer`, `tests/reference/spectral/seed_spheres_pbr.exr`) on the physically based seed
/// scene, which has no dispersion but saturated colours: a red ball and a green glass ball
/// (transmittance (0.2, 1, 0.2) at each of its two interfaces). Spectrally, the square of the
/// glass's upsampled spectrum is not the upsampled square of its RGB, so the green caustic of a
/// spectral renderer is not an RGB renderer's: the comparison is with Mitsuba's spectral image,
/// over 4 × 4 blocks as `validation.rs` compares, within its noise + 3 %, the image and the
/// caustic's means within 1 %. And the test can tell: the RGB reference's caustic differs
/// from the spectral one by more than the allowance.
#[test]
fn the_seed_scene_matches_mitsuba_s_spectral_variant() {
    use crate::support::Reference;
    use crate::support::{VcmComparison, vcm_against_reference};
    use caustic::compare::region_mean;
    // The green caustic under the glass ball (the rectangle validation.rs names).
    let caustic = (214, 128, 250, 157);
    let VcmComparison {
        reference,
        image,
        whole,
        block,
        allowed,
    } = vcm_against_reference("spectral/seed_spheres_pbr", 64, true);
    let mask = &reference.mask;
    let caustic_ratio = region_mean(&image, Some(mask), caustic)
        / region_mean(&reference.image, Some(mask), caustic);
    let rgb = Reference::load("seed_spheres_pbr");
    let rgb_caustic_ratio = region_mean(&rgb.image, Some(mask), caustic)
        / region_mean(&reference.image, Some(mask), caustic);
    eprintln!(
        "spectral vcm against Mitsuba's spectral image: 4x4-block relative RMSE {:.4} (allowed \
         {allowed:.4}), per pixel {:.4}, mean ratio {:.4}, caustic ratio {caustic_ratio:.4}; \
         Mitsuba's RGB caustic over its spectral one {rgb_caustic_ratio:.4}",
        block.relative_rmse, whole.relative_rmse, whole.mean_ratio
    );
    assert!(
        (whole.mean_ratio - 1.0).abs() <= 0.01,
        "{}",
        whole.mean_ratio
    );
    assert!((caustic_ratio - 1.0).abs() <= 0.01, "{caustic_ratio}");
    assert!(
        block.relative_rmse <= allowed,
        "{} over {allowed}",
        block.relative_rmse
    );
    assert!(
        (rgb_caustic_ratio - 1.0).abs() > 0.03,
        "the RGB and spectral references agree ({rgb_caustic_ratio}): the test cannot tell"
    );
}

/// The pixels of `image` whose colour is far from grey: the largest channel over the sum
/// above 0.5 (grey is 1/3), among the pixels brighter than the image's mean.
fn strongly_coloured_pixels(image: &Image) -> usize {
    let sums = image.pixels.iter().map(|p| p[0] + p[1] + p[2]);
    let bright = sums.sum::<f32>() / image.pixels.len() as f32;
    (image.pixels.iter())
        .filter(|p| {
            let sum = p[0] + p[1] + p[2];
            sum > bright && p[0].max(p[1]).max(p[2]) / sum > 0.5
        })
        .count()
}

#[test]
fn the_diamond_shows_its_fire_in_spectral_mode_and_none_in_rgb() {
    // scenes/spectral/diamond.toml, small: white lights, a colourless stone and a grey floor,
    // so every colour in the image is dispersion's. In RGB the stone takes one index and its
    // flashes are white.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/spectral/diamond.toml");
    let mut scene = caustic::io::scene::load_scene(&path).unwrap();
    assert!(scene.settings.spectral && scene.settings.integrator == Integrator::Vcm);
    scene.camera.width = 100;
    scene.camera.height = 75;
    let spectral = render(&scene, 16);
    scene.settings.spectral = false;
    let rgb = render(&scene, 16);
    let (fire, none) = (
        strongly_coloured_pixels(&spectral),
        strongly_coloured_pixels(&rgb),
    );
    eprintln!("strongly coloured pixels: spectral {fire}, RGB {none}");
    assert!(spectral.pixels.iter().all(|p| p.is_finite()));
    // 16 with the dim sky of 2026-12-25 (14 without; of 7500 pixels; the stone covers about 900).
    assert!(fire >= 5, "spectral: {fire}");
    assert_eq!(none, 0, "RGB");
}

/// An area-lit scene in spectral mode against Mitsuba's `llvm_ad_spectral`: the tutorials'
/// Cornell box with a glass ball (`tests/reference/spectral/cornell_caustic.*`, 3072 samples
/// per pixel, noise 2.27 %, 0.52 % over 4 × 4 blocks): the image mean within 1 %, the 4 × 4
/// blocks within the reference's noise + 3 % (2.7 % against 3.6 % allowed when written).
/// Where the seed scene's test has a point light, here next-event estimation, connections and
/// light tracing from an area light carry the pass's wavelengths. Mitsuba's RGB and spectral
/// images of this box agree to 0.8 % over blocks, so this checks spectral `vcm`'s weights and
/// noise with an area light, not colours that only a spectral renderer gets right (the seed
/// scene's test does that).
#[test]
fn the_cornell_box_matches_mitsuba_s_spectral_variant() {
    use crate::support::{VcmComparison, vcm_against_reference};
    let VcmComparison {
        image,
        whole,
        block,
        allowed,
        ..
    } = vcm_against_reference("spectral/cornell_caustic", 48, true);
    eprintln!(
        "spectral vcm against Mitsuba's spectral Cornell box: 4x4-block relative RMSE {:.4} \
         (allowed {allowed:.4}), per pixel {:.4}, mean ratio {:.4}",
        block.relative_rmse, whole.relative_rmse, whole.mean_ratio
    );
    assert!(image.pixels.iter().all(|p| p.is_finite()));
    assert!(
        (whole.mean_ratio - 1.0).abs() <= 0.01,
        "{}",
        whole.mean_ratio
    );
    assert!(
        block.relative_rmse <= allowed,
        "{} over {allowed}",
        block.relative_rmse
    );
}
