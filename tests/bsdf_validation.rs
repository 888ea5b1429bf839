//! The BSDFs rendered against Mitsuba 3: the scenes `tests/reference/bsdf_*.xml` (every BSDF of
//! Mitsuba's that caustic has, normal and bump maps among them, seen directly and lit by area
//! lights) rendered by caustic's progressive integrator and compared with Mitsuba's renders of
//! the same files (`path` for surfaces seen through their glossy and delta lobes, `ptracer` for
//! the rough glass's caustic; made by `tests/reference/make_references.sh`, noise in their
//! JSON); `mesh_attributes.xml`, the `mesh_attribute` and `rawconstant` textures; and
//! `area_emitters.xml`, area lights seen at grazing angles.
//!
//! As in `tests/validation.rs`: two renders with different seeds, their mean compared over the
//! pixels the reference can see (a `ptracer` reference is black where the camera sees a
//! delta-only surface directly): the image mean within 2 % of the reference's, and the
//! energy-weighted relative RMSE within `sqrt(σ_ref² + σ_ours²) + 5 %`, `σ` each image's own
//! noise. A few minutes in all, so behind `#[ignore]` (but for the tiny `mesh_attributes` and `area_emitters`):
//! `cargo test --release --test integration bsdf_validation:: -- --ignored`.

use caustic::compare::specular_mask;
use caustic::film::Image;
use caustic::io::image::read_exr;
use caustic::io::scene::load_scene;
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::Integrator;
use std::path::Path;

struct Case {
    name: &'static str,
    /// Progressive passes per render.
    passes: u32,
    /// Whether the reference is a light tracer's (blind to delta surfaces seen directly).
    light_traced: bool,
}

fn reference_noise(name: &str) -> f64 {
    let text = std::fs::read_to_string(format!("tests/reference/{name}.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["noise"]["estimated_full_energy_weighted_rel_noise"]
        .as_f64()
        .unwrap()
}

fn render_case(case: &Case, seed: u64) -> (Image, Vec<bool>) {
    let path = format!("tests/reference/{}.xml", case.name);
    let mut scene = load_scene(Path::new(&path)).unwrap();
    scene.settings.integrator = Integrator::Progressive;
    scene.settings.passes = Some(case.passes);
    scene.settings.samples_per_pixel = 1;
    scene.settings.seed = seed;
    let mask = if case.light_traced {
        specular_mask(&scene, 4)
    } else {
        vec![false; (scene.camera.width * scene.camera.height) as usize]
    };
    (render(&scene, &Progress::hidden()).image, mask)
}

fn check(case: &Case) {
    let reference = read_exr(Path::new(&format!("tests/reference/{}.exr", case.name))).unwrap();
    let (a, mask) = render_case(case, 1);
    let (b, _) = render_case(case, 2);
    let sigma_ref = reference_noise(case.name);
    let two = crate::support::two_renders_against((&a, &b), &reference, &mask, sigma_ref, |c| {
        c.energy_rel_rmse
    });
    let (c, sigma_ours, allowed) = (two.comparison, two.sigma_ours, two.allowed);
    eprintln!(
        "{}: mean ratio {:.4}, energy rel RMSE {:.4} (allowed {allowed:.4}: σ_ref {sigma_ref:.4}, \
         σ_ours {sigma_ours:.4}), per-pixel {:.4} (robust {:.4}), 4x4 {:.4}",
        case.name, c.mean_ratio, c.energy_rel_rmse, c.rel_rmse, c.rel_rmse_robust, c.block_rel_rmse
    );
    crate::support::assert_agrees(case.name, c.mean_ratio, c.energy_rel_rmse, allowed);
}

/// Rough gold (GGX) and copper (Beckmann), rough and smooth plastic.
#[test]
#[ignore]
fn metals_and_plastics_match_mitsuba() {
    check(&Case {
        name: "bsdf_metals",
        passes: 64,
        light_traced: false,
    });
}

/// Principled plastic, metal and coated paint, a blend, a mask and a two-sided panel seen
/// from both sides.
#[test]
#[ignore]
fn principled_and_nested_bsdfs_match_mitsuba() {
    check(&Case {
        name: "bsdf_layered",
        passes: 64,
        light_traced: false,
    });
}

/// Rough glass and its soft caustic, a thin pane's tinted shadow.
#[test]
#[ignore]
fn rough_glass_and_a_pane_match_mitsuba() {
    check(&Case {
        name: "bsdf_glass",
        passes: 64,
        light_traced: true,
    });
}

/// Normal-mapped rough plastic and gold, bump-mapped diffuse and plastic spheres, and a
/// two-sided bump-mapped tile.
#[test]
#[ignore]
fn normal_and_bump_maps_match_mitsuba() {
    check(&Case {
        name: "bsdf_bumps",
        passes: 64,
        light_traced: false,
    });
}

/// A PLY's vertex colours, a PLY's face colours and a rawconstant as diffuse reflectances
/// (`mesh_attributes.xml`, 64 × 48, direct light): cheap, so not ignored.
#[test]
fn mesh_attributes_match_mitsuba() {
    check(&Case {
        name: "mesh_attributes",
        passes: 16,
        light_traced: false,
    });
}

/// Area lights seen from the floor at grazing angles, one with a bitmap radiance, and an
/// emitting sphere without a BSDF (black in Mitsuba 3), direct light only
/// (`area_emitters.xml`, 64 × 48): cheap, so not ignored. Shadow rays that met the light's own
/// plane early made this floor 9 % dark.
#[test]
fn area_emitters_at_grazing_angles_match_mitsuba() {
    check(&Case {
        name: "area_emitters",
        passes: 16,
        light_traced: false,
    });
}

/// The thin principled: a sheet lit through, a glossy thin shell, sheen and flatness, and a
/// nearly clear pane's tinted shadow.
#[test]
#[ignore]
fn thin_principled_matches_mitsuba() {
    check(&Case {
        name: "bsdf_thin",
        passes: 256,
        light_traced: false,
    });
}
