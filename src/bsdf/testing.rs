//! Statistical tests every BSDF must pass (pbrt-v4's and Mitsuba 3's test harnesses):
//! - a chi-square test of the sampled directions against the density `pdf` claims;
//! - the density integrates to at most 1 over the sphere;
//! - each non-delta sample's weight is `eval · |cos| / pdf`, its pdf what `pdf` says;
//! - a white furnace: the expected sample weight (the albedo) is at most 1.

use super::{BsdfContext, Lobes};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::material::Material;
use crate::sampling::Rng;
use crate::sampling::chi2::gamma_q;
use std::f64::consts::PI;

/// Bins in θ and φ of the chi-square test (as Mitsuba's `SphericalDomain` test).
const THETA_BINS: usize = 20;
const PHI_BINS: usize = 40;

/// A direction on the sphere from (θ, φ).
fn direction(theta: f64, phi: f64) -> Vec3 {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new((st * cp) as f32, (st * sp) as f32, ct as f32)
}

/// A local direction at `theta_degrees` from the normal (on the back side for angles past 90°).
pub fn wo_at(theta_degrees: f32) -> Vec3 {
    direction(f64::from(theta_degrees).to_radians(), 0.3)
}

/// The expected counts per (θ, φ) bin for `samples` draws: the pdf integrated over each bin
/// by a midpoint rule on a finer grid.
fn expected_counts(pdf_of: &dyn Fn(Vec3) -> f32, samples: usize) -> Vec<f64> {
    const SUB: usize = 6;
    let mut expected = vec![0.0; THETA_BINS * PHI_BINS];
    let dt = PI / (THETA_BINS * SUB) as f64;
    let dp = 2.0 * PI / (PHI_BINS * SUB) as f64;
    for ti in 0..THETA_BINS * SUB {
        let theta = (ti as f64 + 0.5) * dt;
        let area = theta.sin() * dt * dp;
        for pi in 0..PHI_BINS * SUB {
            let phi = (pi as f64 + 0.5) * dp;
            let pdf = f64::from(pdf_of(direction(theta, phi)));
            expected[(ti / SUB) * PHI_BINS + pi / SUB] += pdf * area * samples as f64;
        }
    }
    expected
}

/// The bin of a direction.
fn bin_of(w: Vec3) -> usize {
    let w = w.normalize();
    let theta = f64::from(w.z).clamp(-1.0, 1.0).acos();
    let mut phi = f64::from(w.y).atan2(f64::from(w.x));
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let t = ((theta / PI * THETA_BINS as f64) as usize).min(THETA_BINS - 1);
    let p = ((phi / (2.0 * PI) * PHI_BINS as f64) as usize).min(PHI_BINS - 1);
    t * PHI_BINS + p
}

/// The outcome of a chi-square test (the statistic and degrees of freedom are shown when a
/// test fails).
#[derive(Debug)]
#[allow(dead_code)]
pub struct ChiSquare {
    /// The statistic.
    pub statistic: f64,
    /// Degrees of freedom after pooling.
    pub dof: usize,
    /// Probability of a statistic at least this large if the sampler follows the pdf.
    pub p_value: f64,
}

/// Samples the non-delta lobes of `material` `samples` times from `wo` and tests the histogram
/// of directions against the pdf (bins with an expected count below 5 are pooled, as pbrt and
/// Mitsuba do). Delta samples are left out (they are not in `pdf`); the test fails if the
/// non-delta samples' share differs from the pdf's integral.
pub fn chi_square(material: &Material, wo: Vec3, samples: usize, seed: u64) -> ChiSquare {
    let ctx = BsdfContext::RADIANCE.only(Lobes::NON_DELTA);
    let mut rng = Rng::for_item(seed, 77, 0);
    let sample = move || {
        let u_lobe = rng.next_f32();
        let u = (rng.next_f32(), rng.next_f32());
        material
            .sample(wo, u_lobe, u, ctx)
            .filter(|s| !s.is_delta() && s.pdf > 0.0)
            .map(|s| s.wi)
    };
    chi_square_of(&|wi| material.pdf(wo, wi, ctx), sample, samples)
}

/// The chi-square test of any sampler (`None`: no direction) against any density.
pub fn chi_square_of(
    pdf_of: &dyn Fn(Vec3) -> f32,
    mut sample: impl FnMut() -> Option<Vec3>,
    samples: usize,
) -> ChiSquare {
    let expected = expected_counts(pdf_of, samples);
    let mut observed = vec![0.0f64; expected.len()];
    for _ in 0..samples {
        if let Some(wi) = sample() {
            observed[bin_of(wi)] += 1.0;
        }
    }
    let missing: f64 = samples as f64 - observed.iter().sum::<f64>();
    let expected_missing: f64 = samples as f64 - expected.iter().sum::<f64>();
    // Sort bins by expected count and pool the small ones (with the samples that gave no
    // direction, which the pdf's deficit of mass predicts).
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut dof) = (0.0, 0usize);
    let (mut pooled_e, mut pooled_o) = (expected_missing.max(0.0), missing);
    for i in order {
        if expected[i] < 5.0 {
            pooled_e += expected[i];
            pooled_o += observed[i];
        } else {
            let d = observed[i] - expected[i];
            statistic += d * d / expected[i];
            dof += 1;
        }
    }
    if pooled_e >= 5.0 {
        let d = pooled_o - pooled_e;
        statistic += d * d / pooled_e;
        dof += 1;
    } else if pooled_o > pooled_e + 5.0 * (pooled_e.max(1.0)).sqrt() + 5.0 {
        // Many more samples where the pdf says there are (next to) none.
        statistic = f64::INFINITY;
    }
    let dof = dof.saturating_sub(1).max(1);
    let p_value = if statistic.is_finite() {
        gamma_q(dof as f64 / 2.0, statistic / 2.0)
    } else {
        0.0
    };
    ChiSquare {
        statistic,
        dof,
        p_value,
    }
}

/// The integral of the (non-delta) pdf over the sphere.
pub fn pdf_integral(material: &Material, wo: Vec3) -> f64 {
    let ctx = BsdfContext::RADIANCE;
    let (nt, np) = (400, 400);
    let dt = PI / nt as f64;
    let dp = 2.0 * PI / np as f64;
    let mut sum = 0.0;
    for ti in 0..nt {
        let theta = (ti as f64 + 0.5) * dt;
        for pi in 0..np {
            let phi = (pi as f64 + 0.5) * dp;
            sum += f64::from(material.pdf(wo, direction(theta, phi), ctx)) * theta.sin() * dt * dp;
        }
    }
    sum
}

/// The mean sample weight from `wo`: the directional albedo, with delta lobes included.
pub fn albedo(material: &Material, wo: Vec3, samples: usize, ctx: BsdfContext) -> Rgb {
    let mut rng = Rng::for_item(5, 78, 0);
    let mut sum = Rgb::ZERO;
    for _ in 0..samples {
        let u_lobe = rng.next_f32();
        let u = (rng.next_f32(), rng.next_f32());
        if let Some(s) = material.sample(wo, u_lobe, u, ctx) {
            sum += s.weight;
        }
    }
    sum / samples as f32
}

/// Checks that every non-delta sample's weight and pdf agree with `eval` and `pdf`.
pub fn check_sample_consistency(material: &Material, wo: Vec3, samples: usize) {
    let ctx = BsdfContext::RADIANCE;
    let mut rng = Rng::for_item(9, 79, 0);
    for _ in 0..samples {
        let u_lobe = rng.next_f32();
        let u = (rng.next_f32(), rng.next_f32());
        let Some(s) = material.sample(wo, u_lobe, u, ctx) else {
            continue;
        };
        assert!(
            s.weight.is_finite() && s.weight.min_element() >= 0.0,
            "{s:?}"
        );
        if s.is_delta() {
            continue;
        }
        let pdf = material.pdf(wo, s.wi, ctx);
        assert!(
            (pdf - s.pdf).abs() <= 1e-3 * pdf.max(1e-3),
            "pdf {pdf} vs sampled {}",
            s.pdf
        );
        let want = material.eval(wo, s.wi, ctx) * s.wi.z.abs() / s.pdf;
        assert!(
            (want - s.weight).abs().max_element() <= 1e-3 * want.max_element().max(1e-3),
            "weight {} vs eval·cos/pdf {want}",
            s.weight
        );
    }
}

/// Runs every test on `material` from a range of incident angles (front side, and the back
/// side when `back` is set).
pub fn check_material(material: &Material, back: bool) {
    let mut angles = vec![0.0f32, 30.0, 60.0, 85.0];
    if back {
        angles.extend([100.0, 150.0, 180.0]);
    }
    for (i, &theta) in angles.iter().enumerate() {
        let wo = wo_at(theta);
        let chi = chi_square(material, wo, 200_000, i as u64);
        assert!(
            chi.p_value > 1e-4,
            "chi-square at θo = {theta}°: {chi:?} for {material:?}"
        );
        let integral = pdf_integral(material, wo);
        assert!(
            integral <= 1.0 + 1e-2,
            "pdf integrates to {integral} at {theta}°"
        );
        check_sample_consistency(material, wo, 10_000);
        // Energy: importance (unlike radiance, which refraction compresses by η²) is never
        // created.
        let a = albedo(material, wo, 50_000, BsdfContext::IMPORTANCE);
        assert!(a.max_element() <= 1.0 + 1e-2, "albedo {a} at {theta}°");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{ClassicMaterial, Diffuse};

    #[test]
    fn incomplete_gamma_matches_known_values() {
        // Q(1, x) = e^(−x); Q(k/2, x/2) is the chi-square survival function.
        for x in [0.1f64, 1.0, 5.0, 20.0] {
            assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-10, "{x}");
        }
        // χ² with 10 dof at 18.307 has p = 0.05.
        assert!((gamma_q(5.0, 18.307 / 2.0) - 0.05).abs() < 1e-4);
    }

    #[test]
    fn the_chi_square_test_catches_a_wrong_sampler() {
        use crate::sampling::cosine_hemisphere;
        let cosine_pdf = |w: Vec3| w.z.max(0.0) * std::f32::consts::FRAC_1_PI;
        let mut rng = Rng::for_item(3, 80, 0);
        let mut cosine = || Some(cosine_hemisphere(rng.next_f32(), rng.next_f32()));
        let right = chi_square_of(&cosine_pdf, &mut cosine, 100_000);
        assert!(right.p_value > 1e-4, "{right:?}");
        // Uniform hemisphere directions tested against the cosine density must fail.
        let mut rng = Rng::for_item(3, 81, 0);
        let mut uniform = || {
            let z = rng.next_f32();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
            Some(Vec3::new(r * phi.cos(), r * phi.sin(), z))
        };
        let wrong = chi_square_of(&cosine_pdf, &mut uniform, 100_000);
        assert!(wrong.p_value < 1e-6, "{wrong:?}");
        // So must a sampler that loses a tenth of its samples the pdf says it keeps.
        let mut rng = Rng::for_item(3, 82, 0);
        let mut lossy = || {
            let d = cosine_hemisphere(rng.next_f32(), rng.next_f32());
            (rng.next_f32() > 0.1).then_some(d)
        };
        let lost = chi_square_of(&cosine_pdf, &mut lossy, 100_000);
        assert!(lost.p_value < 1e-6, "{lost:?}");
    }

    #[test]
    fn smooth_and_diffuse_materials_pass_every_test() {
        use crate::material::{Conductor, Dielectric};
        let materials = [
            Material::Diffuse(Diffuse {
                reflectance: Rgb::new(0.9, 0.5, 0.1),
                two_sided: false,
            }),
            Material::Classic(ClassicMaterial {
                reflectivity: 0.3,
                color: Rgb::new(0.2, 0.9, 0.4),
                ..ClassicMaterial::default()
            }),
            Material::Dielectric(Dielectric {
                int_ior: 1.5,
                ext_ior: 1.0,
                absorption: Rgb::ZERO,
                specular_reflectance: Rgb::ONE,
                specular_transmittance: Rgb::ONE,
            }),
            Material::Conductor(Conductor {
                reflectance: Rgb::ONE,
                complex_ior: Some((Rgb::new(0.2, 0.9, 1.1), Rgb::new(3.9, 2.4, 2.2))),
                two_sided: false,
            }),
        ];
        for m in &materials {
            check_material(m, true);
        }
    }

    #[test]
    fn lossless_smooth_dielectric_and_perfect_mirror_have_albedo_one() {
        use crate::material::{Conductor, Dielectric};
        let glass = Material::Dielectric(Dielectric {
            int_ior: 1.5,
            ext_ior: 1.0,
            absorption: Rgb::ZERO,
            specular_reflectance: Rgb::ONE,
            specular_transmittance: Rgb::ONE,
        });
        for theta in [0.0f32, 45.0, 80.0, 120.0, 170.0] {
            let a = albedo(&glass, wo_at(theta), 20_000, BsdfContext::IMPORTANCE);
            assert!((a - Rgb::ONE).abs().max_element() < 1e-6, "{theta}: {a}");
        }
        let mirror = Material::Conductor(Conductor::mirror(Rgb::ONE));
        let a = albedo(&mirror, wo_at(30.0), 1000, BsdfContext::IMPORTANCE);
        assert_eq!(a, Rgb::ONE);
    }
}
