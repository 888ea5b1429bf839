//! Spectral rendering against physics (docs/spectral.md): a prism bends each wavelength by
//! Snell's law for its own index, red least; white light through a lossless dispersive slab
//! stays white; an index that does not vary gives the RGB mode's image within noise.

use crate::common::{matte, point_light};
use caustic::color::Rgb;
use caustic::geometry::shape::{Cuboid, Mesh, Plane, Shape};
use caustic::geometry::{Ray, Transform, Vec3};
use caustic::material::Material;
use caustic::photon::spectral::{SpectralPhoton, trace_wavelengths};
use caustic::progress::Progress;
use caustic::sampling::Rng;
use caustic::scene::{Integrator, Object, Scene};
use caustic::spectrum::ior::{Dispersion, Ior};
use caustic::spectrum::sampled::{Sampled, Wavelengths};

/// Lossless classic glass (everything refracts) of index `ior`.
pub(crate) fn lossless(ior: Ior) -> Material {
    let Material::Classic(mut m) = crate::common::lossless_glass(ior.rgb_index()) else {
        unreachable!()
    };
    m.dispersion = Dispersion::of(ior, Ior::Constant(1.0));
    Material::Classic(m)
}

/// The prism's apex angle and the incidence on its first face.
pub(crate) const APEX_DEGREES: f32 = 60.0;
pub(crate) const INCIDENCE_DEGREES: f32 = 70.0;
/// The screen: the plane x = SCREEN_X, facing the prism.
pub(crate) const SCREEN_X: f32 = 4.0;

/// A 60° prism of SF11 (cross-section in the x–y plane: base from (−0.5, 0) to (0.5, 0), apex
/// above, extruded along z) before a matte screen.
pub(crate) fn prism_scene() -> Scene {
    let h = 0.5 * (APEX_DEGREES.to_radians() * 0.5).tan().recip();
    let section = [
        Vec3::new(-0.5, 0.0, 0.0),
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(0.0, h, 0.0),
    ];
    let mut positions = Vec::new();
    for z in [-2.0, 2.0] {
        positions.extend(section.iter().map(|p| *p + Vec3::new(0.0, 0.0, z)));
    }
    // 0 1 2 at z = −2, 3 4 5 at z = +2; wound counter-clockwise seen from outside.
    let indices = vec![
        [0, 2, 1],
        [3, 4, 5],
        [0, 1, 4],
        [0, 4, 3],
        [1, 2, 5],
        [1, 5, 4],
        [2, 0, 3],
        [2, 3, 5],
    ];
    let mesh = Mesh::new(positions, None, indices, &Transform::IDENTITY).expect("prism mesh");
    let mut scene = crate::common::ball_over_floor(1.0, 1.5, -1.0, Vec3::new(0.0, 5.0, 0.0), 0);
    scene.materials = vec![lossless(Ior::glass("sf11").unwrap()), matte()];
    scene.objects = vec![
        Object::new(Shape::Mesh(mesh), 0),
        Object::new(
            Shape::Plane(Plane::new(Vec3::new(SCREEN_X, 0.0, 0.0), -Vec3::X)),
            1,
        ),
    ];
    scene.settings.spectral = true;
    scene
}

/// 2-D direction of angle `degrees` from +x.
pub(crate) fn dir2(degrees: f32) -> Vec3 {
    let a = degrees.to_radians();
    Vec3::new(a.cos(), a.sin(), 0.0)
}

/// Where a ray entering the prism's left face at its middle at [`INCIDENCE_DEGREES`] lands on
/// the screen, by the prism formulas: `sin θ₁ = n sin θ₂`, `θ₃ = A − θ₂`, `sin θ₄ = n sin θ₃`,
/// the ray inside from the first face to the second, then straight to the screen. Also the
/// deviation `θ₁ + θ₄ − A`.
pub(crate) fn snell_landing(n: f32) -> (f32, f32) {
    let a = APEX_DEGREES;
    let theta1 = INCIDENCE_DEGREES.to_radians();
    let theta2 = (theta1.sin() / n).asin();
    let theta3 = a.to_radians() - theta2;
    let theta4 = (n * theta3.sin()).asin();
    // The left face rises at 90° − A/2, so its inward normal points at −A/2; the right face
    // falls at −(90° − A/2), so its outward normal points at +A/2.
    let inward = -a / 2.0;
    let inside = dir2(inward + theta2.to_degrees());
    let outside = dir2(a / 2.0 - theta4.to_degrees());
    let h = 0.5 / (a.to_radians() * 0.5).tan();
    let apex = Vec3::new(0.0, h, 0.0);
    let entry = (Vec3::new(-0.5, 0.0, 0.0) + apex) * 0.5;
    let right_normal = dir2(a / 2.0);
    let s = (apex - entry).dot(right_normal) / inside.dot(right_normal);
    let exit = entry + inside * s;
    let y = exit.y + (SCREEN_X - exit.x) * outside.y / outside.x;
    (y, (theta1 + theta4).to_degrees() - a)
}

/// The photon of hero wavelength `lambda` sent at the prism's left face as [`snell_landing`]
/// has it.
fn traced_landing(scene: &Scene, lambda: f32) -> SpectralPhoton {
    let h = 0.5 / (APEX_DEGREES.to_radians() * 0.5).tan();
    let entry = (Vec3::new(-0.5, 0.0, 0.0) + Vec3::new(0.0, h, 0.0)) * 0.5;
    let dir = dir2(-APEX_DEGREES / 2.0 + INCIDENCE_DEGREES);
    let ray = Ray::new(entry - dir * 2.0, dir);
    let wavelengths = Wavelengths::with_hero(lambda);
    let mut landed = Vec::new();
    let mut rng = Rng::for_item(1, 2, 3);
    trace_wavelengths(
        scene,
        ray,
        wavelengths,
        Sampled::ONE,
        &mut rng,
        &mut |p, _| landed.push(p),
    );
    assert_eq!(landed.len(), 1, "one landing at {lambda} nm");
    landed[0]
}

#[test]
fn a_prism_bends_each_wavelength_by_snells_law_and_red_least() {
    let scene = prism_scene();
    let sf11 = Ior::glass("sf11").unwrap();
    // A 512-pixel image of a 4-unit-wide screen has pixels of 1/128.
    let pixel = 4.0 / 512.0;
    let mut previous: Option<(f32, f32)> = None;
    for lambda in [400.0f32, 450.0, 500.0, 550.0, 600.0, 650.0, 700.0, 780.0] {
        let photon = traced_landing(&scene, lambda);
        let (y, deviation) = snell_landing(sf11.at(lambda));
        assert!(
            (photon.position.y - y).abs() < pixel,
            "{lambda} nm: landed at y = {}, Snell's law says {y}",
            photon.position.y
        );
        assert!((photon.position.x - SCREEN_X).abs() < 1e-3);
        // Only the hero went through the dispersive prism, carrying the four's weight.
        assert!(photon.wavelengths.hero_only);
        assert_eq!(photon.power, Sampled::new(4.0, 0.0, 0.0, 0.0));
        // Longer wavelengths deviate less, so they land higher (the prism bends downwards).
        if let Some((last_y, last_deviation)) = previous {
            assert!(deviation < last_deviation, "{lambda} nm deviates less");
            assert!(
                photon.position.y > last_y + pixel,
                "{lambda} nm lands above"
            );
        }
        previous = Some((photon.position.y, deviation));
    }
    // The spread is a real one: SF11's dispersion over 400–700 nm, 8.7° here (74.9° at 400 nm,
    // 66.2° at 700 nm), hundreds of pixels on the screen.
    let (_, d400) = snell_landing(sf11.at(400.0));
    let (_, d700) = snell_landing(sf11.at(700.0));
    assert!(d400 - d700 > 8.0, "{d400} {d700}");
}

/// A point light over a slab of SF11 over a matte floor.
pub(crate) fn slab_scene(ior: Ior, photons: u64) -> Scene {
    let mut scene =
        crate::common::ball_over_floor(1.0, 1.5, -1.0, Vec3::new(0.3, 4.0, 0.2), photons);
    scene.lights = vec![point_light(Vec3::new(0.3, 4.0, 0.2), 1.0)];
    scene.materials = vec![lossless(ior), matte()];
    let slab = Transform::from_srt(
        Vec3::new(3.0, 0.5, 3.0),
        Vec3::new(20.0, 0.0, 10.0),
        Vec3::ZERO,
    )
    .unwrap();
    scene.objects[0] = Object::new(Shape::Cuboid(Cuboid::new(slab)), 0);
    scene
}

#[test]
fn white_light_through_a_lossless_dispersive_slab_stays_white() {
    let photons = 400_000;
    let mut scene = slab_scene(Ior::glass("sf11").unwrap(), photons);
    let rgb = caustic::photon::trace::trace_photons(&scene, photons, &|_| {});
    scene.settings.spectral = true;
    let spectral = caustic::photon::trace::trace_photons(&scene, photons, &|_| {});
    let total = |p: &caustic::photon::trace::PhotonPass| {
        p.photons.iter().fold(Rgb::ZERO, |s, ph| s + ph.power)
    };
    let (a, b) = (total(&rgb), total(&spectral));
    // The RGB photons are white; the spectral ones, each a single wavelength's colour after
    // the slab, add up to the same white: each channel within 1 %.
    assert!(a.x > 0.0 && (a.x - a.y).abs() < 1e-3 * a.y && (a.z - a.y).abs() < 1e-3 * a.y);
    for c in 0..3 {
        assert!(
            (b[c] - a[c]).abs() < 0.01 * a[c],
            "channel {c}: spectral {b}, RGB {a}"
        );
    }
}

/// Mean of each 8 × 8 block of an image.
fn blocks(image: &caustic::film::Image) -> Vec<Rgb> {
    let (w, h) = (image.width, image.height);
    let mut out = Vec::new();
    for by in 0..h / 8 {
        for bx in 0..w / 8 {
            let mut s = Rgb::ZERO;
            for y in 0..8 {
                for x in 0..8 {
                    s += image.get(bx * 8 + x, by * 8 + y);
                }
            }
            out.push(s / 64.0);
        }
    }
    out
}

fn rms(a: &[Rgb], b: &[Rgb]) -> f32 {
    let sum: f32 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (*x - *y).length_squared())
        .sum();
    (sum / a.len() as f32).sqrt()
}

#[test]
fn a_constant_index_renders_the_rgb_image_within_noise() {
    // The seed's setting: a glass ball over a floor under a point light, with its caustic; the
    // ball's index given as a flat table, which is the constant 1.5 exactly.
    let mut scene =
        crate::common::ball_over_floor(1.0, 1.5, -1.0, Vec3::new(0.5, 4.0, 0.5), 200_000);
    let flat = Ior::parse("400:1.5, 700:1.5").unwrap().unwrap();
    assert_eq!(flat, Ior::Constant(1.5));
    scene.materials[0] = lossless(flat);
    scene.settings.caustic_scale = 0.05;
    scene.settings.gather_radius = 0.3;
    scene.settings.samples_per_pixel = 16;
    let render = |scene: &Scene| caustic::render::render(scene, &Progress::hidden()).image;
    let rgb = blocks(&render(&scene));
    scene.settings.spectral = true;
    let spectral_a = blocks(&render(&scene));
    scene.settings.seed = 7;
    let spectral_b = blocks(&render(&scene));
    let mean = |b: &[Rgb]| b.iter().fold(Rgb::ZERO, |s, c| s + *c) / b.len() as f32;
    let (m_rgb, m_a) = (mean(&rgb), mean(&spectral_a));
    eprintln!("means: RGB {m_rgb}, spectral {m_a}");
    assert!(m_rgb.y > 0.0);
    // Means within 1 %, per channel.
    assert!(
        (m_a - m_rgb).abs().max_element() < 0.01 * m_rgb.max_element(),
        "{m_a} {m_rgb}"
    );
    // Blocks differ from RGB's no more than two spectral renders of other seeds differ from
    // each other, plus 1 % of the mean (the RGB render has its own photon noise too).
    let noise = rms(&spectral_a, &spectral_b);
    let diff = rms(&spectral_a, &rgb);
    eprintln!("block RMS: spectral vs RGB {diff}, spectral seed to seed {noise}");
    assert!(
        diff < 1.5 * noise + 0.01 * m_rgb.length(),
        "{diff} vs noise {noise}"
    );
}

#[test]
fn a_white_background_seen_through_a_dispersive_slab_stays_white() {
    // Each camera sample splits at the slab's first face into its four wavelengths, each bent
    // by its own index; leaving the parallel faces, each goes on parallel to where it came from
    // and sees the same grey background: the colour comes back grey.
    let mut scene = crate::common::ball_over_floor(1.0, 1.5, -1.0, Vec3::new(0.0, 5.0, 0.0), 0);
    let background = Rgb::splat(0.5);
    scene.background = background;
    scene.materials = vec![lossless(Ior::glass("sf11").unwrap())];
    let slab = Transform::from_srt(
        Vec3::new(2.0, 2.0, 0.4),
        Vec3::new(25.0, 30.0, 0.0),
        Vec3::new(0.0, 0.5, 5.0),
    )
    .unwrap();
    scene.objects = vec![Object::new(Shape::Cuboid(Cuboid::new(slab)), 0)];
    scene.settings.spectral = true;
    scene.settings.samples_per_pixel = 16;
    let image = caustic::render::render(&scene, &Progress::hidden()).image;
    let mean = image.pixels.iter().fold(Rgb::ZERO, |s, c| s + *c) / image.pixels.len() as f32;
    eprintln!("mean through and beside the slab: {mean}");
    assert!(
        (mean - background).abs().max_element() < 0.005,
        "{mean} vs {background}"
    );
}

/// The first material of a Mitsuba scene whose one shape has `bsdf`.
fn mitsuba_material(bsdf: &str) -> Result<Material, String> {
    let text = format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
    );
    caustic::io::scene::mitsuba::parse(&text, std::path::Path::new("test.xml"))
        .map(|s| s.materials[0].clone())
        .map_err(|e| e.to_string())
}

#[test]
fn mitsuba_dielectrics_read_dispersive_indices_as_an_extension() {
    let table = mitsuba_material(
        r#"<bsdf type="dielectric"><spectrum name="int_ior" value="400:1.53, 550:1.52, 700:1.51"/></bsdf>"#,
    )
    .unwrap();
    let Material::Dielectric(d) = &table else {
        panic!("{table:?}")
    };
    // An RGB render takes 550 nm; the spectral one sees the table.
    assert_eq!(d.int_ior, 1.52);
    let dispersion = d.dispersion.as_ref().expect("dispersive");
    assert!((dispersion.int.at(475.0) - 1.525).abs() < 1e-6);
    // A named glass by string; Mitsuba's own "bk7" keeps Mitsuba's constant in RGB.
    for (bsdf, rgb) in [
        (
            r#"<bsdf type="roughdielectric"><string name="int_ior" value="SF11"/></bsdf>"#,
            None,
        ),
        (
            r#"<bsdf type="thindielectric"><string name="int_ior" value="bk7"/></bsdf>"#,
            Some(1.5046 / 1.000277),
        ),
    ] {
        let m = mitsuba_material(bsdf).unwrap();
        assert!(m.dispersion().is_some(), "{bsdf}");
        if let (Material::ThinDielectric(t), Some(eta)) = (&m, rgb) {
            assert!((t.eta - eta).abs() < 1e-6);
        }
    }
    // A flat spectrum is the constant, and not dispersive.
    let flat = mitsuba_material(
        r#"<bsdf type="dielectric"><spectrum name="int_ior" value="1.33"/></bsdf>"#,
    )
    .unwrap();
    assert!(flat.dispersion().is_none());
    // Errors name the parameter and what is wrong.
    let e = mitsuba_material(
        r#"<bsdf type="dielectric"><spectrum name="int_ior" value="500:1.5, 400:1.6"/></bsdf>"#,
    )
    .unwrap_err();
    assert!(e.contains("int_ior") && e.contains("increasing"), "{e}");
    let e =
        mitsuba_material(r#"<bsdf type="dielectric"><string name="int_ior" value="sf1"/></bsdf>"#)
            .unwrap_err();
    assert!(e.contains("did you mean") && e.contains("sf11"), "{e}");
}

#[test]
fn toml_scenes_read_dispersive_indices_and_the_spectral_switch() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/spectral/dispersive-ball.toml");
    let scene = caustic::io::scene::load_scene(&path).unwrap();
    assert!(scene.settings.spectral);
    assert!(scene.dispersion_warning().is_none());
    let mut rgb = scene.clone();
    rgb.settings.spectral = false;
    let warning = rgb.dispersion_warning().expect("one warning in RGB");
    assert!(warning.contains("550 nm"), "{warning}");
    let text = |material: &str, render: &str| {
        format!(
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n[render]\n{render}\n\
             [materials.glass]\ntype = \"dielectric\"\n{material}\n\
             [[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"glass\"\n"
        )
    };
    let parse = |t: String| caustic::io::scene::toml::parse(&t, std::path::Path::new("s.toml"));
    for ior in [
        "\"cauchy: 1.5046, 0.0042\"",
        "\"sellmeier: 1.03961212, 0.231792344, 1.01046945, 0.00600069867, 0.0200179144, 103.560653\"",
        "\"400:1.53, 700:1.51\"",
        "\"sapphire\"",
    ] {
        let s = parse(text(&format!("int_ior = {ior}"), "")).unwrap();
        assert!(s.materials[0].dispersion().is_some(), "{ior}");
    }
    let e = parse(text("int_ior = \"cauchy: 1.5\"", ""))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("s.toml:") && e.contains("int_ior") && e.contains("cauchy"),
        "{e}"
    );
    let e = parse(text("", "spectral = true\nintegrator = \"progressive\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("spectral") && e.contains("whitted"), "{e}");
    let s = parse(text("", "spectral = true\nintegrator = \"vcm\"")).unwrap();
    assert!(s.settings.spectral && s.settings.integrator == Integrator::Vcm);
}

/// Runs `caustic render SCENE -o OUTPUT` plus `extra` on a tiny image.
fn render_cli(
    scene: &std::path::Path,
    output: &std::path::Path,
    extra: &[&str],
) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(output)
        .args([
            "--width",
            "16",
            "--height",
            "12",
            "--photons",
            "2000",
            "--spp",
            "1",
        ])
        .args(extra)
        .output()
        .expect("the binary runs")
}

#[test]
fn the_command_line_warns_once_in_rgb_and_refuses_spectral_where_it_is_not_built() {
    let dir = crate::support::fresh_dir("spectral-cli");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // The ball scene without its `spectral = true`: an RGB render, one warning.
    let text = std::fs::read_to_string(root.join("scenes/spectral/dispersive-ball.toml")).unwrap();
    let rgb_scene =
        crate::support::write_in(&dir, "ball-rgb.toml", text.replace("spectral = true\n", ""));
    let out = render_cli(&rgb_scene, &dir.join("rgb.png"), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert_eq!(
        stderr.matches("varies with wavelength").count(),
        1,
        "{stderr}"
    );
    assert!(stderr.contains("550 nm"), "{stderr}");
    // `--spectral` renders it, without the warning.
    let out = render_cli(&rgb_scene, &dir.join("spectral.png"), &["--spectral"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("varies with wavelength"), "{stderr}");
    assert!(dir.join("spectral.png").exists());
    // Under another integrator: exit 2, saying where it is built, nothing written.
    let refused = dir.join("refused.png");
    let out = render_cli(
        &rgb_scene,
        &refused,
        &["--spectral", "--integrator", "progressive"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("whitted"), "{stderr}");
    assert!(!refused.exists());
}

#[test]
fn a_mitsuba_scene_asked_for_spectral_renders_with_vcm_and_says_so() {
    // Mitsuba scenes render with `progressive`, which has no spectral mode: `--spectral`
    // without `--integrator` takes `vcm` (one note); named, `progressive` is still refused.
    let dir = crate::support::fresh_dir("spectral-mitsuba-cli");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = root.join("tests/reference/cornell_caustic.xml");
    let image = dir.join("spectral.exr");
    let out = render_cli(&scene, &image, &["--spectral", "--passes", "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert_eq!(
        stderr.matches("rendering with the vcm integrator").count(),
        1,
        "{stderr}"
    );
    let pixels = caustic::io::image::read_exr(&image)
        .expect("the image was written")
        .pixels;
    assert!(pixels.iter().all(|p| p.is_finite()));
    assert!(
        pixels.iter().any(|p| p.max_element() > 0.0),
        "the box is lit"
    );
    // In RGB nothing changes and nothing is said.
    let out = render_cli(&scene, &dir.join("rgb.exr"), &["--passes", "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("vcm"), "{stderr}");
    let refused = dir.join("refused.exr");
    let out = render_cli(
        &scene,
        &refused,
        &["--spectral", "--integrator", "progressive"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(!refused.exists());
}
