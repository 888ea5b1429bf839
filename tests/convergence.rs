//! The progressive integrator converges: its error against a committed Mitsuba 3 reference
//! keeps falling as the passes double, with no floor.
//!
//! Theory (Knaus and Zwicker 2011): with `r_i² = r_1² i^(α−1)` the mean of `N` passes has a
//! caustic variance `∝ N^(−α)` and a bias `∝ mean(r_i²) ∝ N^(α−1)` where the caustic is smooth;
//! next to a caustic's sharp rim the bias is a blur of width `∝ r`, whose squared L2 norm is
//! `∝ mean(r_i) ∝ N^((α−1)/2)`; path-traced light has variance `∝ N^(−1)`. So with α = 2/3 the
//! squared error against the exact image falls as `N^s` with `s` between −1 (pure noise) and
//! −1/6 (rim blur only), never levelling off. With a fixed radius (α = 1) the bias stays: the
//! squared error levels off at the squared bias, which both checks below catch: with
//! `radius_alpha = 1` the error (less the reference's noise) is 32.1, 30.9, 30.5, 30.3, 30.2 %
//! from 4 to 64 passes, the doublings from 4 passes on gain only 8, 2.3, 1.5 and 0.4 % of the
//! squared error, and the fitted slope is −0.12 (`a_fixed_radius_levels_off`, ignored). With
//! α = 2/3 the same run falls 40.5 → 16.8 %, every doubling gains 22–31 %, slope −0.41.
//!
//! The squared error against the reference also holds the reference's own noise, which does
//! not fall with our passes: it is subtracted (`relative_rmse_noise` of its JSON) before the
//! fit. The first radius is set to 0.25 (four times what the automatic rule picks here) so that
//! the bias matters against the noise within 64 passes: at the automatic radius the noise
//! dominates that long, and a fixed radius would not be seen.

use crate::support;

use caustic::compare::compare;
use caustic::render::RenderOptions;
use support::{Reference, slope};

const PASSES: u32 = 64;

/// `(N, E² − σ_ref²)` at `N = 1, 2, 4, …, PASSES` passes of the seed scene, where `E` is the
/// relative RMSE against the reference.
fn squared_errors(radius_alpha: f32) -> Vec<(u64, f64)> {
    let mut reference = Reference::load("seed_spheres_pbr");
    reference.scene.settings.initial_radius = Some(0.25);
    reference.scene.settings.radius_alpha = radius_alpha;
    let mut errors = Vec::new();
    RenderOptions::new()
        .passes(PASSES)
        .render_with(&reference.scene, |update| {
            let n = update.accumulator.passes();
            if n.is_power_of_two() {
                let image = update.accumulator.image();
                let e = compare(&image, &reference.image, Some(&reference.mask), 0.0).relative_rmse;
                eprintln!("{n} passes: relative RMSE {e:.4}");
                errors.push((n, e * e - reference.noise * reference.noise));
            }
        })
        .unwrap();
    errors
}

#[test]
fn error_keeps_falling_as_passes_double() {
    let errors = squared_errors(2.0 / 3.0);
    assert_eq!(errors.len(), 7, "six doublings");
    for pair in errors.windows(2) {
        let ((n0, e0), (n1, e1)) = (pair[0], pair[1]);
        // Even the slowest term, the rim's blur, gains 1 − 2^(−1/6) = 11 % a doubling.
        assert!(
            e1 > 0.0 && e1 <= 0.9 * e0,
            "{n0} → {n1} passes: squared error {e0} → {e1}"
        );
    }
    let xs: Vec<f64> = errors.iter().map(|(n, _)| (*n as f64).ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|(_, e)| e.ln()).collect();
    let s = slope(&xs, &ys);
    eprintln!("log-log slope of the squared error: {s:.3}");
    // Theory allows −1 down to −1/6 (the rim blur alone, the slowest term); this scene mixes
    // noise and blur and measures −0.41, a fixed radius −0.12. −0.3 splits the two.
    assert!((-1.1..=-0.3).contains(&s), "slope {s}");
}

/// The checks above fail for a biased estimator: with a fixed radius the squared error levels
/// off. `cargo test --release --test integration convergence:: -- --ignored`
#[test]
#[ignore = "shows the convergence test failing for a fixed radius; half a minute"]
fn a_fixed_radius_levels_off() {
    let errors = squared_errors(1.0);
    let last = &errors[errors.len() - 2..];
    assert!(
        last[1].1 > 0.9 * last[0].1,
        "a fixed radius still converges? {errors:?}"
    );
}
