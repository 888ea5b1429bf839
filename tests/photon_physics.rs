//! The photon pass against physics: energy bookkeeping and geometric optics.

use crate::common;

use caustic::color::Rgb;
use caustic::geometry::{Ray, Vec3};
use caustic::io::scene::load_scene;
use caustic::photon::Photon;
use caustic::photon::trace::{trace_one, trace_photons};
use caustic::sampling::{Rng, hammersley};
use common::ball_over_floor;
use std::path::Path;

/// The summed power, accumulated in f64: a million f32 additions would lose a percent.
fn total_power(photons: &[Photon]) -> Rgb {
    let sum = photons.iter().fold([0f64; 3], |s, p| {
        [
            s[0] + p.power.x as f64,
            s[1] + p.power.y as f64,
            s[2] + p.power.z as f64,
        ]
    });
    Rgb::new(sum[0] as f32, sum[1] as f32, sum[2] as f32)
}

#[test]
fn stored_energy_never_exceeds_emitted_energy_in_the_seed_scene() {
    let mut scene = load_scene(Path::new("scenes/seed-spheres.toml")).unwrap();
    for seed in 0..3 {
        scene.settings.seed = seed;
        let pass = trace_photons(&scene, 200_000, &|_| {});
        let stored = total_power(&pass.photons);
        assert!(!pass.photons.is_empty());
        assert!(pass.emitted == 200_000);
        for c in 0..3 {
            assert!(
                stored[c] <= pass.emitted_energy[c] * (1.0 + 1e-5),
                "channel {c}: stored {} > emitted {}",
                stored[c],
                pass.emitted_energy[c]
            );
        }
    }
}

/// With a lossless glass ball (everything refracts) and the light at three radii above its
/// centre, every photon that enters the ball leaves it heading down (the largest deviation,
/// at grazing incidence, is 2(90° − 41.8°) = 96.4° for n = 1.5, and the emission cone's
/// half-angle is asin(1/3) = 19.5°, so the exit ray is at most 77° from straight down) and
/// lands on the floor. So the stored energy must equal the emitted energy times the fraction
/// of directions that meet the ball: (1 − cos α) / 2 with sin α = R / d.
#[test]
fn a_lossless_glass_ball_delivers_all_the_light_it_intercepts_to_the_floor() {
    let (radius, distance) = (1.0f32, 3.0f32);
    let mut scene = ball_over_floor(radius, 1.5, -2.0, Vec3::new(0.0, distance, 0.0), 0);
    // Both emission modes must deliver the same energy: isotropic, and aimed at the ball.
    for aiming in [false, true] {
        scene.settings.photon_aiming = aiming;
        check_lossless_ball(&scene, radius, distance);
    }
}

fn check_lossless_ball(scene: &caustic::scene::Scene, radius: f32, distance: f32) {
    let n = 1_000_000;
    let pass = trace_photons(scene, n, &|_| {});
    let stored = total_power(&pass.photons).x as f64;
    let sin_a = (radius / distance) as f64;
    let fraction = (1.0 - (1.0 - sin_a * sin_a).sqrt()) / 2.0;
    let expected = pass.emitted_energy.x as f64 * fraction;
    let relative = (stored - expected).abs() / expected;
    assert!(
        relative < 2e-3,
        "stored {stored}, expected {expected} (relative error {relative})"
    );
    // Every stored photon is on the floor, heading down.
    assert!(pass.objects.iter().all(|&o| o == 1));
    assert!(pass.photons.iter().all(|p| p.direction.y < 0.0));
}

/// Photons from a far point light through a paraxial aperture (radius `aperture` around the
/// axis) onto a ball lens of radius 1 at the origin, stored on a floor at `floor_y`.
fn ball_lens_spot(n: f32, floor_y: f32, aperture: f32) -> Vec<Photon> {
    let scene = ball_over_floor(1.0, n, floor_y, Vec3::new(0.0, 1e3, 0.0), 0);
    let light = Vec3::new(0.0, 1e3, 0.0);
    let count = 20_000u32;
    let mut photons = Vec::new();
    for i in 0..count {
        let (u, v) = hammersley(i, count, (0.0, 0.0));
        // Uniform over the aperture disc in the plane y = 1 (just above the ball).
        let r = aperture * u.sqrt();
        let phi = 2.0 * std::f32::consts::PI * v;
        let target = Vec3::new(r * phi.cos(), 1.0, r * phi.sin());
        let ray = Ray::new(light, (target - light).normalize());
        let mut rng = Rng::for_item(7, 99, i as u64);
        trace_one(&scene, ray, Rgb::ONE, &mut rng, &mut |p, _| photons.push(p));
    }
    photons
}

fn rms_radius(photons: &[Photon]) -> f32 {
    let sum: f32 = photons
        .iter()
        .map(|p| p.position.x * p.position.x + p.position.z * p.position.z)
        .sum();
    (sum / photons.len() as f32).sqrt()
}

#[test]
fn a_ball_lens_focuses_at_the_paraxial_focal_length() {
    for n in [1.5f32, 1.8] {
        // Effective focal length measured from the centre: f = nR / (2(n − 1)).
        let f = n / (2.0 * (n - 1.0));
        let aperture = 0.1;
        let at_focus = ball_lens_spot(n, -f, aperture);
        let nearer = ball_lens_spot(n, -f * 0.85, aperture);
        let farther = ball_lens_spot(n, -f * 1.15, aperture);
        assert!(at_focus.len() > 19_000, "photons lost: {}", at_focus.len());
        let (s_focus, s_near, s_far) = (
            rms_radius(&at_focus),
            rms_radius(&nearer),
            rms_radius(&farther),
        );
        assert!(
            s_focus < s_near && s_focus < s_far,
            "n {n}: rms spot radius {s_near} at 0.85 f, {s_focus} at f, {s_far} at 1.15 f"
        );
        // The spot shrinks to a small fraction of the aperture at the focus.
        assert!(s_focus < 0.15 * aperture, "n {n}: spot {s_focus}");
        // The photon density peaks on the axis: the central disc (radius a/10) holds more
        // photons per area than any ring around it.
        let ring = aperture * 0.1;
        let mut counts = [0usize; 10];
        for p in &at_focus {
            let r = (p.position.x * p.position.x + p.position.z * p.position.z).sqrt();
            let bin = (r / ring) as usize;
            if bin < counts.len() {
                counts[bin] += 1;
            }
        }
        let density = |i: usize| counts[i] as f32 / ((2 * i + 1) as f32);
        assert!(
            (1..counts.len()).all(|i| density(0) > density(i)),
            "n {n}: radial counts {counts:?}"
        );
    }
}
