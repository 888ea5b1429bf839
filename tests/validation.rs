//! caustic's progressive integrator (what every Mitsuba scene renders with) against Mitsuba 3's
//! `ptracer` references in `tests/reference/` (made by `tests/reference/make_references.sh`;
//! see its README).
//!
//! Each scene is held to a **fixed** allowance: the relative RMSE
//! `sqrt(mean((a − b)²)) / mean(b)` over the pixels the reference can see
//! (`caustic::compare`), unclamped, at most the reference's own noise in that metric + 3 %; the
//! image mean and the mean over a rectangle holding the scene's caustic within 1 % of the
//! reference's. The allowance does not depend on caustic's own noise: a noisier or more biased
//! render fails.
//!
//! At the CI budget (tens of seconds a scene on a loaded 2-core machine) the progressive image
//! is still too noisy per pixel for that allowance on two of the scenes (the glass ball's
//! focused spot: 26 % at 64 passes against 5.9 % + 3 %; the Cornell box's path-traced
//! indirect light: 11 % against 1.5 % + 3 %), so the default tests compare 4 × 4 block means —
//! with the references' box pixel filter exactly the images of a camera of a quarter the
//! resolution — against the reference's noise over the same blocks + 3 %. The per-pixel
//! comparison at full resolution runs with many more passes behind `#[ignore]`:
//!
//! ```text
//! cargo test --release --test integration validation:: -- --ignored
//! ```

use crate::support;

use caustic::compare::{compare, region_mean};
use caustic::render::RenderOptions;
use support::{Reference, block_mask, blocks};

/// A reference scene, the pixel rectangle `[x0, x1) × [y0, y1)` that holds its caustic, and
/// the passes of its CI-budget and its full-resolution comparisons.
struct Case {
    name: &'static str,
    caustic: (u32, u32, u32, u32),
    passes: u32,
    full_passes: u32,
}

const GLASS_SPHERE: Case = Case {
    // The focused spot of the glass ball and its glow: smaller than a pixel, the slowest to
    // converge.
    name: "glass_sphere",
    caustic: (100, 110, 180, 160),
    passes: 128,
    full_passes: 2048,
};
const MIRROR_AND_GLASS: Case = Case {
    // The mirror's reflected spot on the back wall.
    name: "mirror_and_glass",
    caustic: (80, 40, 140, 82),
    passes: 16,
    full_passes: 64,
};
const CORNELL_CAUSTIC: Case = Case {
    // The glass ball's caustic on the floor, lit by the area light.
    name: "cornell_caustic",
    caustic: (225, 190, 260, 212),
    passes: 64,
    full_passes: 512,
};
const SEED_SPHERES_PBR: Case = Case {
    // The green caustic under the seed's glass ball.
    name: "seed_spheres_pbr",
    caustic: (214, 128, 250, 157),
    passes: 16,
    full_passes: 128,
};

/// Renders `case` with `passes` passes and checks it against its reference, per pixel or over
/// 4 × 4 blocks.
fn check(case: &Case, passes: u32, per_block: bool) {
    let reference = Reference::load(case.name);
    let rendered = RenderOptions::new()
        .passes(passes)
        .render(&reference.scene)
        .unwrap();
    let image = rendered.image();
    let mask = &reference.mask;
    let whole = compare(&image, &reference.image, Some(mask), 0.0);
    let (error, noise) = if per_block {
        let c = compare(
            &blocks(&image),
            &blocks(&reference.image),
            Some(&block_mask(mask, image.width)),
            0.0,
        );
        (c.relative_rmse, reference.block_noise)
    } else {
        (whole.relative_rmse, reference.noise)
    };
    let allowed = noise + 0.03;
    let caustic_ratio = region_mean(&image, Some(mask), case.caustic)
        / region_mean(&reference.image, Some(mask), case.caustic);
    eprintln!(
        "{} ({passes} passes, {}): relative RMSE {error:.4} (allowed {allowed:.4}: \
         reference noise {noise:.4}), per pixel {:.4}, mean ratio {:.4}, caustic ratio \
         {caustic_ratio:.4}, error estimate {:?}, {:.1} s",
        case.name,
        if per_block { "4x4 blocks" } else { "pixels" },
        whole.relative_rmse,
        whole.mean_ratio,
        rendered.error_estimate(),
        rendered.outcome.total_ms / 1000.0,
    );
    assert!(
        (whole.mean_ratio - 1.0).abs() <= 0.01,
        "{}: mean ratio {}",
        case.name,
        whole.mean_ratio
    );
    assert!(
        (caustic_ratio - 1.0).abs() <= 0.01,
        "{}: caustic region mean ratio {caustic_ratio}",
        case.name
    );
    assert!(
        error <= allowed,
        "{}: relative RMSE {error} over {allowed}",
        case.name
    );
}

#[test]
fn glass_sphere_matches_mitsuba() {
    check(&GLASS_SPHERE, GLASS_SPHERE.passes, true);
}

#[test]
fn mirror_and_glass_matches_mitsuba() {
    check(&MIRROR_AND_GLASS, MIRROR_AND_GLASS.passes, true);
}

#[test]
fn cornell_caustic_matches_mitsuba() {
    check(&CORNELL_CAUSTIC, CORNELL_CAUSTIC.passes, true);
}

#[test]
fn seed_spheres_pbr_matches_mitsuba() {
    check(&SEED_SPHERES_PBR, SEED_SPHERES_PBR.passes, true);
}

#[test]
#[ignore = "minutes: cargo test --release --test integration validation:: -- --ignored"]
fn every_pixel_of_glass_sphere_matches_mitsuba() {
    check(&GLASS_SPHERE, GLASS_SPHERE.full_passes, false);
}

#[test]
#[ignore = "minutes: cargo test --release --test integration validation:: -- --ignored"]
fn every_pixel_of_mirror_and_glass_matches_mitsuba() {
    check(&MIRROR_AND_GLASS, MIRROR_AND_GLASS.full_passes, false);
}

#[test]
#[ignore = "minutes: cargo test --release --test integration validation:: -- --ignored"]
fn every_pixel_of_cornell_caustic_matches_mitsuba() {
    check(&CORNELL_CAUSTIC, CORNELL_CAUSTIC.full_passes, false);
}

#[test]
#[ignore = "minutes: cargo test --release --test integration validation:: -- --ignored"]
fn every_pixel_of_seed_spheres_pbr_matches_mitsuba() {
    check(&SEED_SPHERES_PBR, SEED_SPHERES_PBR.full_passes, false);
}
