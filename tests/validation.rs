//! caustic's physically based mode against Mitsuba 3's `ptracer` references in
//! `tests/reference/` (made by `tests/reference/make_references.sh`; see its README).
//!
//! For each scene the test renders caustic's image twice with different seeds, masks the pixels
//! that see glass or mirrors directly (black in a particle tracer's image), and checks:
//! - the mean over the compared pixels, and over a caustic region, within 2 % of the
//!   reference's;
//! - the energy-weighted relative RMSE `sqrt(Σ(a − b)² / Σ b²)` against the reference within
//!   `sqrt(σ_ref² + σ_ours²) + 5 %`, where `σ_ref` is the reference's own noise (measured by its
//!   script from two independent half renders) and `σ_ours` is ours, measured the same way from
//!   the two renders here: an image that differs from the reference only by both images' noise
//!   stays under the first term, and the 5 % is what we allow for the photon map's bias (the
//!   blur of caustic edges and peaks by density estimation).

use caustic::compare::{compare, region_mean, specular_mask};
use caustic::film::Image;
use caustic::io::image::read_exr;
use caustic::io::load_scene;
use caustic::progress::Progress;
use caustic::render::render;
use std::path::Path;

/// A reference scene and the pixel rectangle `[x0, x1) × [y0, y1)` that holds its caustic.
struct Case {
    name: &'static str,
    caustic: (u32, u32, u32, u32),
    spp: u32,
}

const CASES: &[Case] = &[
    // The focused spot of the glass ball and its glow.
    Case {
        name: "glass_sphere",
        caustic: (100, 110, 180, 160),
        // The focused spot is smaller than a pixel: it needs more samples per pixel.
        spp: 16,
    },
    // The mirror's reflected spot on the back wall.
    Case {
        name: "mirror_and_glass",
        caustic: (80, 40, 140, 82),
        spp: 8,
    },
    // The glass ball's caustic on the floor, lit by the area light.
    Case {
        name: "cornell_caustic",
        caustic: (225, 190, 260, 212),
        spp: 4,
    },
    // The green caustic under the seed's glass ball.
    Case {
        name: "seed_spheres_pbr",
        caustic: (214, 128, 250, 157),
        spp: 8,
    },
];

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
    scene.settings.integrator = caustic::scene::Integrator::PhotonMapping;
    scene.settings.samples_per_pixel = case.spp;
    scene.settings.seed = seed;
    // k-nearest density estimation overestimates next to the sharp rims of caustics, by an
    // amount that shrinks with the gather radius, as 1/sqrt(photons): about 4 % in the seed
    // scene's caustic at 10^6 photons, 2 % at 4·10^6. Aimed photons are cheap, so use many.
    scene.settings.photons = 8_000_000;
    let mask = specular_mask(&scene, 4);
    (render(&scene, &Progress::hidden()).image, mask)
}

fn check(case: &Case) {
    let reference = read_exr(Path::new(&format!("tests/reference/{}.exr", case.name))).unwrap();
    let (a, mask) = render_case(case, 1);
    let (b, _) = render_case(case, 2);
    // Our own noise, from the two renders as the reference's from its two halves: the mean
    // image has σ ≈ rms(a − b) / 2 relative.
    let sigma_ours = compare(&a, &b, Some(&mask), 0.0).energy_rel_rmse / 2.0;
    let mean = Image {
        width: a.width,
        height: a.height,
        pixels: a
            .pixels
            .iter()
            .zip(&b.pixels)
            .map(|(x, y)| (*x + *y) * 0.5)
            .collect(),
    };
    let c = compare(&mean, &reference, Some(&mask), 0.0);
    let sigma_ref = reference_noise(case.name);
    let allowed = (sigma_ref * sigma_ref + sigma_ours * sigma_ours).sqrt() + 0.05;
    let ours_caustic = region_mean(&mean, Some(&mask), case.caustic);
    let ref_caustic = region_mean(&reference, Some(&mask), case.caustic);
    let caustic_ratio = ours_caustic / ref_caustic;
    eprintln!(
        "{}: mean ratio {:.4}, caustic ratio {caustic_ratio:.4}, energy rel RMSE {:.4} \
         (allowed {allowed:.4}: σ_ref {sigma_ref:.4}, σ_ours {sigma_ours:.4}), \
         per-pixel {:.4} (robust {:.4}), 4x4 {:.4}",
        case.name, c.mean_ratio, c.energy_rel_rmse, c.rel_rmse, c.rel_rmse_robust, c.block_rel_rmse
    );
    assert!(
        (c.mean_ratio - 1.0).abs() < 0.02,
        "{}: mean ratio {}",
        case.name,
        c.mean_ratio
    );
    assert!(
        (caustic_ratio - 1.0).abs() < 0.02,
        "{}: caustic region mean ratio {caustic_ratio}",
        case.name
    );
    assert!(
        c.energy_rel_rmse < allowed,
        "{}: relative RMSE {} over {allowed}",
        case.name,
        c.energy_rel_rmse
    );
}

#[test]
fn glass_sphere_matches_mitsuba() {
    check(&CASES[0]);
}

#[test]
fn mirror_and_glass_matches_mitsuba() {
    check(&CASES[1]);
}

#[test]
fn cornell_caustic_matches_mitsuba() {
    check(&CASES[2]);
}

#[test]
fn seed_spheres_pbr_matches_mitsuba() {
    check(&CASES[3]);
}
