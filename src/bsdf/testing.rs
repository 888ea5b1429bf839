//! Statistical tests every BSDF must pass (pbrt-v4's and Mitsuba 3's test harnesses):
//! - a chi-square test of the sampled directions against the density `pdf` claims;
//! - the density integrates to at most 1 over the sphere;
//! - each non-delta sample's weight is `eval · |cos| / pdf`, its pdf what `pdf` says;
//! - a white furnace: the expected sample weight (the albedo) is at most 1.

use super::microfacet::MicrofacetKind;
use super::{BsdfContext, BsdfSample, Lobes, Uniforms};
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

/// `∫∫ pdf sin θ dθ dφ` over `[t0, t1] × [p0, p1]`, adaptively: a 4×4 and an 8×8 midpoint
/// rule are compared and the rectangle split in four where they disagree by more than `tol`.
/// Narrow lobes at grazing angles, squeezed against the horizon, need the refinement: a fixed
/// grid misses most of their mass.
fn integrate_rect(
    pdf_of: &dyn Fn(Vec3) -> f32,
    (t0, t1): (f64, f64),
    (p0, p1): (f64, f64),
    tol: f64,
    depth: u32,
) -> f64 {
    let midpoint = |n: usize| {
        let (dt, dp) = ((t1 - t0) / n as f64, (p1 - p0) / n as f64);
        let mut sum = 0.0;
        for i in 0..n {
            let theta = t0 + (i as f64 + 0.5) * dt;
            let w = theta.sin() * dt * dp;
            for j in 0..n {
                let phi = p0 + (j as f64 + 0.5) * dp;
                sum += f64::from(pdf_of(direction(theta, phi))) * w;
            }
        }
        sum
    };
    let coarse = midpoint(4);
    let fine = midpoint(8);
    if (fine - coarse).abs() <= tol || depth >= 9 {
        // Richardson: the midpoint rule's error falls as h², so this cancels its first term.
        return (4.0 * fine - coarse) / 3.0;
    }
    let (tm, pm) = (0.5 * (t0 + t1), 0.5 * (p0 + p1));
    let tol = tol * 0.5;
    integrate_rect(pdf_of, (t0, tm), (p0, pm), tol, depth + 1)
        + integrate_rect(pdf_of, (t0, tm), (pm, p1), tol, depth + 1)
        + integrate_rect(pdf_of, (tm, t1), (p0, pm), tol, depth + 1)
        + integrate_rect(pdf_of, (tm, t1), (pm, p1), tol, depth + 1)
}

/// The pdf's mass in each (θ, φ) bin.
fn bin_masses(pdf_of: &dyn Fn(Vec3) -> f32) -> Vec<f64> {
    let dt = PI / THETA_BINS as f64;
    let dp = 2.0 * PI / PHI_BINS as f64;
    let mut masses = Vec::with_capacity(THETA_BINS * PHI_BINS);
    for ti in 0..THETA_BINS {
        for pi in 0..PHI_BINS {
            let t = (ti as f64 * dt, (ti + 1) as f64 * dt);
            let p = (pi as f64 * dp, (pi + 1) as f64 * dp);
            masses.push(integrate_rect(pdf_of, t, p, 2e-6, 0));
        }
    }
    masses
}

/// The expected counts per (θ, φ) bin for `samples` draws.
fn expected_counts(pdf_of: &dyn Fn(Vec3) -> f32, samples: usize) -> Vec<f64> {
    bin_masses(pdf_of)
        .into_iter()
        .map(|m| m * samples as f64)
        .collect()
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

/// What the harness needs of a BSDF: [`Material`] itself, or a deliberately broken stand-in
/// with which the tests below show that each check catches the defect it is for.
pub trait UnderTest: std::fmt::Debug {
    /// `f(wo, wi)`.
    fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb;
    /// The density of `sample`.
    fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32;
    /// A sampled direction.
    fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample>;
    /// The kinds of lobe it has.
    fn lobes(&self) -> Lobes;
}

impl UnderTest for Material {
    fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        Material::eval(self, wo, wi, ctx)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        Material::pdf(self, wo, wi, ctx)
    }
    fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        Material::sample(self, wo, u, ctx)
    }
    fn lobes(&self) -> Lobes {
        Material::lobes(self)
    }
}

/// Samples `material` `samples` times from `wo` in `ctx` and tests the histogram of the
/// directions with a density against `pdf` (bins with an expected count below 5 are pooled, as
/// pbrt and Mitsuba do). Delta samples are counted as giving no direction: `pdf` leaves them
/// out, so its integral falls short by their share, which the test checks too.
pub fn chi_square_in(
    material: &dyn UnderTest,
    wo: Vec3,
    ctx: BsdfContext,
    samples: usize,
    seed: u64,
) -> ChiSquare {
    let sample = density_sampler(material, wo, ctx, seed);
    chi_square_of(&|wi| material.pdf(wo, wi, ctx), sample, samples)
}

/// The directions `material` samples from `wo` in `ctx` with a density (`None` for a delta
/// sample or none), from the stream `seed` — the same for the histogram and the pdf's mass.
fn density_sampler<'a>(
    material: &'a dyn UnderTest,
    wo: Vec3,
    ctx: BsdfContext,
    seed: u64,
) -> impl FnMut() -> Option<Vec3> + 'a {
    let mut rng = Rng::for_item(seed, 77, 0);
    move || {
        let u = Uniforms::draw(&mut rng);
        material
            .sample(wo, u, ctx)
            .filter(|s| !s.is_delta() && s.pdf > 0.0)
            .map(|s| s.wi)
    }
}

/// [`chi_square_in`] with the pdf's bin masses given (to share them with the pdf integral).
fn chi_square_with(
    material: &dyn UnderTest,
    wo: Vec3,
    ctx: BsdfContext,
    masses: &[f64],
    samples: usize,
    seed: u64,
) -> ChiSquare {
    let sample = density_sampler(material, wo, ctx, seed);
    let expected: Vec<f64> = masses.iter().map(|m| m * samples as f64).collect();
    chi_square_counts(expected, sample, samples)
}

/// [`chi_square_in`] for the density lobes alone (radiance, delta lobes masked out).
pub fn chi_square(material: &dyn UnderTest, wo: Vec3, samples: usize, seed: u64) -> ChiSquare {
    chi_square_in(
        material,
        wo,
        BsdfContext::RADIANCE.only(Lobes::NON_DELTA),
        samples,
        seed,
    )
}

/// The chi-square test of any sampler (`None`: no direction) against any density.
pub fn chi_square_of(
    pdf_of: &dyn Fn(Vec3) -> f32,
    sample: impl FnMut() -> Option<Vec3>,
    samples: usize,
) -> ChiSquare {
    chi_square_counts(expected_counts(pdf_of, samples), sample, samples)
}

/// The chi-square test of a sampler against expected counts per bin.
fn chi_square_counts(
    expected: Vec<f64>,
    mut sample: impl FnMut() -> Option<Vec3>,
    samples: usize,
) -> ChiSquare {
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

/// The integral of the (non-delta) pdf over the sphere, in `ctx`.
pub fn pdf_integral_in(material: &dyn UnderTest, wo: Vec3, ctx: BsdfContext) -> f64 {
    bin_masses(&|wi| material.pdf(wo, wi, ctx)).iter().sum()
}

/// The integral of the (non-delta) pdf over the sphere, every lobe allowed.
pub fn pdf_integral(material: &dyn UnderTest, wo: Vec3) -> f64 {
    pdf_integral_in(material, wo, BsdfContext::RADIANCE)
}

/// The mean sample weight from `wo` and its standard error: the directional albedo, with delta
/// lobes included.
pub fn albedo_with_error(
    material: &dyn UnderTest,
    wo: Vec3,
    samples: usize,
    ctx: BsdfContext,
) -> (Rgb, Rgb) {
    let mut rng = Rng::for_item(5, 78, 0);
    let mut sum = Rgb::ZERO;
    let mut sum2 = Rgb::ZERO;
    for _ in 0..samples {
        let u = Uniforms::draw(&mut rng);
        if let Some(s) = material.sample(wo, u, ctx) {
            sum += s.weight;
            sum2 += s.weight * s.weight;
        }
    }
    let n = samples as f32;
    let mean = sum / n;
    let variance = (sum2 / n - mean * mean).max(Rgb::ZERO);
    (mean, (variance / n).powf(0.5))
}

/// The mean sample weight from `wo`: the directional albedo, with delta lobes included.
pub fn albedo(material: &dyn UnderTest, wo: Vec3, samples: usize, ctx: BsdfContext) -> Rgb {
    albedo_with_error(material, wo, samples, ctx).0
}

/// Whether every non-delta sample's weight and pdf agree with `eval` and `pdf` (and every
/// weight is finite and non-negative): the first disagreement, if any.
pub fn sample_consistency(
    material: &dyn UnderTest,
    wo: Vec3,
    samples: usize,
    ctx: BsdfContext,
) -> Result<(), String> {
    let mut rng = Rng::for_item(9, 79, 0);
    for _ in 0..samples {
        let u = Uniforms::draw(&mut rng);
        let Some(s) = material.sample(wo, u, ctx) else {
            continue;
        };
        if !(s.weight.is_finite() && s.weight.min_element() >= 0.0 && s.pdf > 0.0) {
            return Err(format!("bad sample {s:?}"));
        }
        if s.is_delta() {
            continue;
        }
        let pdf = material.pdf(wo, s.wi, ctx);
        if (pdf - s.pdf).abs() > 1e-3 * pdf.max(1e-3) {
            return Err(format!("pdf {pdf} vs sampled {} at {}", s.pdf, s.wi));
        }
        let want = material.eval(wo, s.wi, ctx) * s.wi.z.abs() / s.pdf;
        if (want - s.weight).abs().max_element() > 1e-3 * want.max_element().max(1e-3) {
            return Err(format!(
                "weight {} vs eval·cos/pdf {want} at {}",
                s.weight, s.wi
            ));
        }
    }
    Ok(())
}

/// The adjoint relation every physical BSDF obeys: what importance transport sees from `wo` to
/// `wi` is what radiance transport sees from `wi` to `wo`, `f*(wo, wi) = f(wi, wo)` (Veach
/// 1997, §5.3); for reflection it is plain reciprocity, `f(wo, wi) = f(wi, wo)` in either
/// mode, and through a refracting interface it holds only with radiance's `1/η²`. Tried on
/// directions spread over the sphere and on sampled ones (which land in narrow lobes): the
/// first pair that breaks it, if any.
pub fn reciprocity(material: &dyn UnderTest, back_side: bool) -> Result<(), String> {
    reciprocity_in(
        material,
        BsdfContext {
            back_side,
            ..BsdfContext::RADIANCE
        },
    )
}

/// [`reciprocity`] at the hit `base` describes (its side, uv and surface).
pub fn reciprocity_in(material: &dyn UnderTest, base: BsdfContext) -> Result<(), String> {
    let radiance = BsdfContext {
        mode: crate::bsdf::TransportMode::Radiance,
        ..base
    };
    let importance = BsdfContext {
        mode: crate::bsdf::TransportMode::Importance,
        ..base
    };
    let mut rng = Rng::for_item(11, 83, 0);
    let mut pairs = Vec::new();
    for _ in 0..3000 {
        let a = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
        let b = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
        pairs.push((a, b));
        // The direction's numbers before the lobe's: this check's own stream.
        let dir = (rng.next_f32(), rng.next_f32());
        let u = Uniforms {
            lobe: rng.next_f32(),
            dir,
        };
        if let Some(s) = material.sample(a, u, radiance) {
            if !s.is_delta() {
                pairs.push((a, s.wi));
            }
        }
    }
    for (wo, wi) in pairs {
        if wo.z.abs() < 1e-3 || wi.z.abs() < 1e-3 {
            continue;
        }
        let forward = material.eval(wo, wi, radiance);
        let adjoint = material.eval(wi, wo, importance);
        let scale = forward.max_element().max(adjoint.max_element());
        if (forward - adjoint).abs().max_element() > 1e-3 * scale + 1e-6 {
            return Err(format!(
                "f({wo}, {wi}) = {forward} in radiance, but f*({wi}, {wo}) = {adjoint}"
            ));
        }
        if wo.z * wi.z > 0.0 {
            let reversed = material.eval(wi, wo, radiance);
            if (forward - reversed).abs().max_element() > 1e-3 * scale + 1e-6 {
                return Err(format!(
                    "reflection f({wo}, {wi}) = {forward} but f({wi}, {wo}) = {reversed}"
                ));
            }
        }
    }
    Ok(())
}

/// The directional albedo in importance mode from each of `angles` (degrees; past 90° the back
/// side), with its Monte Carlo error: for furnace tests.
pub fn albedos(material: &Material, angles: &[f32], ctx: BsdfContext) -> Vec<(f32, Rgb, Rgb)> {
    angles
        .iter()
        .map(|&theta| {
            let (a, e) = albedo_with_error(material, wo_at(theta), 40_000, ctx);
            (theta, a, e)
        })
        .collect()
}

/// Calls `check(kind, αu, αv, visible)` for both distributions at roughnesses from 0.02 to 0.9
/// (four isotropic ones, then the `anisotropic` pairs), with visible normals sampled and with
/// all normals: the microfacet models' exhaustive runs.
pub fn at_every_roughness(
    anisotropic: &[(f32, f32)],
    mut check: impl FnMut(MicrofacetKind, f32, f32, bool),
) {
    let isotropic = [(0.02, 0.02), (0.05, 0.05), (0.3, 0.3), (0.9, 0.9)];
    for kind in [MicrofacetKind::Beckmann, MicrofacetKind::Ggx] {
        for &(au, av) in isotropic.iter().chain(anisotropic) {
            for visible in [true, false] {
                check(kind, au, av, visible);
            }
        }
    }
}

/// The furnace of a lossless microfacet model as its roughness vanishes, for both
/// distributions: `material(kind, α)`, for each of `alphas` (decreasing), keeps at most all
/// the importance from each of `angles` (within 3σ), loses no more than at the rougher α
/// before it (the light single scattering leaves out shrinks with α), and at α ≤ 0.001 keeps
/// all of it within `smooth_tolerance`.
#[track_caller]
pub fn assert_lossless_as_roughness_vanishes(
    alphas: &[f32],
    angles: &[f32],
    smooth_tolerance: f32,
    material: impl Fn(MicrofacetKind, f32) -> Material,
) {
    for kind in [MicrofacetKind::Beckmann, MicrofacetKind::Ggx] {
        let what = format!("{kind:?}");
        assert_lossless_for(&what, alphas, angles, smooth_tolerance, |alpha| {
            material(kind, alpha)
        });
    }
}

/// [`assert_lossless_as_roughness_vanishes`] for one distribution, `what`.
#[track_caller]
fn assert_lossless_for(
    what: &str,
    alphas: &[f32],
    angles: &[f32],
    smooth_tolerance: f32,
    material: impl Fn(f32) -> Material,
) {
    let mut previous = vec![0.0f32; angles.len()];
    for &alpha in alphas {
        let m = material(alpha);
        for (i, (theta, a, e)) in albedos(&m, angles, BsdfContext::IMPORTANCE)
            .into_iter()
            .enumerate()
        {
            assert!(
                a.x <= 1.0 + 3.0 * e.x + 1e-6,
                "{what} α {alpha} {theta}°: {a}"
            );
            assert!(
                a.x >= previous[i] - 3.0 * e.x - 1e-4,
                "{what} α {alpha} {theta}°: {a} lost more than at a larger α"
            );
            previous[i] = a.x;
            if alpha <= 0.001 {
                assert!(
                    (a.x - 1.0).abs() < smooth_tolerance,
                    "{what} {theta}°: {a} ± {e}"
                );
            }
        }
    }
}

/// The incident angles every material is tested from: the front, and with `back` the back
/// (one-sided surfaces must be black there, dielectrics scatter from inside).
pub fn test_angles(back: bool) -> Vec<f32> {
    let mut angles = vec![0.0f32, 30.0, 60.0, 85.0];
    if back {
        angles.extend([100.0, 150.0, 180.0]);
    }
    angles
}

/// Every check of one material from one direction, in `ctx`: the failures.
pub fn failures_at(material: &dyn UnderTest, wo: Vec3, ctx: BsdfContext, seed: u64) -> Vec<String> {
    let mut failures = Vec::new();
    let density = BsdfContext {
        mask: Lobes::NON_DELTA,
        ..ctx
    };
    // With delta lobes, the density lobes are tested both among all lobes (delta samples
    // then give no direction) and alone; without, the two are the same test.
    let contexts: &[BsdfContext] = if material.lobes().intersects(Lobes::DELTA | Lobes::NULL) {
        &[ctx, density]
    } else {
        &[ctx]
    };
    for (i, &c) in contexts.iter().enumerate() {
        let masses = bin_masses(&|wi| material.pdf(wo, wi, c));
        if i == 0 {
            let integral: f64 = masses.iter().sum();
            if integral > 1.0 + 1e-2 {
                failures.push(format!("pdf integrates to {integral}"));
            }
        }
        let chi = chi_square_with(material, wo, c, &masses, 200_000, seed);
        if chi.p_value <= 1e-4 {
            failures.push(format!("chi-square with mask {:?}: {chi:?}", c.mask));
        }
    }
    for mode in [BsdfContext::RADIANCE, BsdfContext::IMPORTANCE] {
        let c = BsdfContext {
            mode: mode.mode,
            ..ctx
        };
        if let Err(e) = sample_consistency(material, wo, 10_000, c) {
            failures.push(e);
        }
    }
    // Energy: importance (unlike radiance, which refraction compresses by η²) is never
    // created; the albedo may exceed one only by its Monte Carlo error.
    let (a, error) = albedo_with_error(
        material,
        wo,
        50_000,
        BsdfContext {
            mode: crate::bsdf::TransportMode::Importance,
            ..ctx
        },
    );
    if (a - 3.0 * error).max_element() > 1.0 + 1e-3 {
        failures.push(format!("albedo {a} ± {error}"));
    }
    failures
}

/// Runs every test on `material` from a range of incident angles (front side, and the back
/// side when `back` is set) and its reciprocity; panics with every failure.
pub fn check_material(material: &Material, back: bool) {
    check(material, back, BsdfContext::RADIANCE, true, true);
}

/// [`check_material`] but for the furnace bound, for a model that is not energy conserving by
/// design (Mitsuba's principled adds its sheen and clearcoat on top of the base lobes, as
/// Burley's does): every other check still applies.
pub fn check_material_but_energy(material: &Material, back: bool) {
    check(material, back, BsdfContext::RADIANCE, false, true);
}

/// [`check_material`] at the hit `ctx` describes (its uv and surface derivatives, for
/// textured materials and normal and bump maps), with the reciprocity test only where the
/// model is `reciprocal` (Mitsuba's normal and bump maps are not: their side test and
/// shadowing look at one direction only).
pub fn check_material_in(material: &Material, back: bool, ctx: BsdfContext, reciprocal: bool) {
    check(material, back, ctx, true, reciprocal);
}

fn check(material: &Material, back: bool, ctx: BsdfContext, energy: bool, reciprocal: bool) {
    let mut failures = Vec::new();
    for (i, &theta) in test_angles(back).iter().enumerate() {
        let wo = wo_at(theta);
        for f in failures_at(material, wo, ctx, i as u64) {
            if energy || !f.starts_with("albedo") {
                failures.push(format!("at θo = {theta}°: {f}"));
            }
        }
    }
    if reciprocal && let Err(e) = reciprocity_in(material, ctx) {
        failures.push(e);
    }
    assert!(
        failures.is_empty(),
        "{material:?}:\n{}",
        failures.join("\n")
    );
}

/// [`check_material`] for a two-sided material seen from its back: the frame turned to the
/// viewer, the context saying so.
pub fn check_back_side(material: &Material) {
    let ctx = BsdfContext {
        back_side: true,
        ..BsdfContext::RADIANCE
    };
    let mut failures = Vec::new();
    for (i, &theta) in test_angles(false).iter().enumerate() {
        for f in failures_at(material, wo_at(theta), ctx, 100 + i as u64) {
            failures.push(format!("back side at θo = {theta}°: {f}"));
        }
    }
    if let Err(e) = reciprocity(material, true) {
        failures.push(format!("back side: {e}"));
    }
    assert!(
        failures.is_empty(),
        "{material:?}:\n{}",
        failures.join("\n")
    );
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

    /// A material with one deliberate defect, to show that the check meant for it fails.
    #[derive(Debug)]
    enum Defect {
        /// Directions drawn from another material, with this one's pdf and weights: only the
        /// distribution is wrong.
        SamplerFrom(Material),
        /// `pdf` (and the sampled pdf) too large by a factor.
        PdfScaled(f32),
        /// Sampled weights off by a factor, `eval` and `pdf` right.
        WeightScaled(f32),
        /// `eval` and sampled weights too large: light created.
        EnergyGain(f32),
        /// Importance transported as if it were radiance (the η² of a refraction applied to
        /// photons): the classic error that makes caustics too dark.
        ImportanceAsRadiance,
        /// A reflection that depends on which direction is which.
        Asymmetric,
    }

    #[derive(Debug)]
    struct Broken {
        material: Material,
        defect: Defect,
    }

    impl Broken {
        fn ctx(&self, ctx: BsdfContext) -> BsdfContext {
            match self.defect {
                Defect::ImportanceAsRadiance => BsdfContext {
                    mode: crate::bsdf::TransportMode::Radiance,
                    ..ctx
                },
                _ => ctx,
            }
        }
    }

    impl UnderTest for Broken {
        fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
            let f = self.material.eval(wo, wi, self.ctx(ctx));
            match self.defect {
                Defect::EnergyGain(k) => f * k,
                Defect::Asymmetric => f * (1.0 + 0.5 * wo.z.abs()),
                _ => f,
            }
        }
        fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
            let p = self.material.pdf(wo, wi, ctx);
            match self.defect {
                Defect::PdfScaled(k) => p * k,
                _ => p,
            }
        }
        fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
            let mut s = match &self.defect {
                Defect::SamplerFrom(other) => {
                    let mut s = other.sample(wo, u, ctx)?;
                    s.pdf = self.pdf(wo, s.wi, ctx);
                    if s.pdf <= 0.0 {
                        return None;
                    }
                    s.weight = self.eval(wo, s.wi, ctx) * (s.wi.z.abs() / s.pdf);
                    return Some(s);
                }
                _ => self.material.sample(wo, u, self.ctx(ctx))?,
            };
            match self.defect {
                Defect::PdfScaled(k) => s.pdf *= k,
                Defect::WeightScaled(k) | Defect::EnergyGain(k) => s.weight *= k,
                Defect::Asymmetric => s.weight *= 1.0 + 0.5 * wo.z.abs(),
                _ => {}
            }
            Some(s)
        }
        fn lobes(&self) -> Lobes {
            self.material.lobes()
        }
    }

    fn rough_metal(alpha: f32) -> Material {
        use crate::material::{Microfacet, MicrofacetKind, RoughConductor};
        Material::RoughConductor(RoughConductor {
            distribution: Microfacet::new(MicrofacetKind::Ggx, alpha, alpha).into(),
            eta: Rgb::ZERO.into(),
            k: Rgb::ONE.into(),
            specular_reflectance: Rgb::ONE.into(),
        })
    }

    fn rough_glass(alpha: f32) -> Material {
        use crate::material::{Microfacet, MicrofacetKind, RoughDielectric};
        Material::RoughDielectric(RoughDielectric {
            dispersion: None,
            distribution: Microfacet::new(MicrofacetKind::Beckmann, alpha, alpha).into(),
            eta: 1.5,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
            absorption: Rgb::ZERO,
        })
    }

    #[test]
    fn each_check_catches_the_defect_it_is_for() {
        let wo = wo_at(40.0);
        let ctx = BsdfContext::RADIANCE;
        // Whether `material` fails the check whose message starts with `check`, from `wo`.
        let fails = |material: &Broken, seed: u64, check: &str| {
            failures_at(material, wo, ctx, seed)
                .iter()
                .any(|f| f.starts_with(check))
        };
        // The sound material passes all of them.
        let sound = Broken {
            material: rough_metal(0.3),
            defect: Defect::WeightScaled(1.0),
        };
        assert!(failures_at(&sound, wo, ctx, 1).is_empty());
        assert!(reciprocity(&sound, false).is_ok());

        // A sampler drawing from roughness 0.36 while its pdf says 0.3.
        let skewed = Broken {
            material: rough_metal(0.3),
            defect: Defect::SamplerFrom(rough_metal(0.36)),
        };
        let chi = chi_square(&skewed, wo, 200_000, 1);
        assert!(chi.p_value < 1e-6, "{chi:?}");
        assert!(sample_consistency(&skewed, wo, 10_000, ctx).is_ok());

        // A pdf 20 % too large integrates to more than one.
        let heavy = Broken {
            material: rough_metal(0.3),
            defect: Defect::PdfScaled(1.2),
        };
        assert!(pdf_integral(&sound, wo) <= 1.0);
        assert!(fails(&heavy, 1, "pdf integrates"));

        // Weights 5 % off eval · cos / pdf.
        let off = Broken {
            material: rough_metal(0.3),
            defect: Defect::WeightScaled(1.05),
        };
        assert!(sample_consistency(&off, wo, 10_000, ctx).is_err());

        // A white metal that creates 5 % light fails the furnace.
        let gain = Broken {
            material: rough_metal(0.01),
            defect: Defect::EnergyGain(1.05),
        };
        assert!(fails(&gain, 2, "albedo"));

        // Photons through glass scaled by 1/η² lose energy a lossless interface keeps, and
        // break the adjoint relation.
        let dark = Broken {
            material: rough_glass(0.001),
            defect: Defect::ImportanceAsRadiance,
        };
        let (a, _) = albedo_with_error(&dark, wo_at(0.0), 20_000, BsdfContext::IMPORTANCE);
        assert!((a.x - 1.0).abs() > 0.3, "{a}");
        let (a, _) = albedo_with_error(
            &rough_glass(0.001),
            wo_at(0.0),
            20_000,
            BsdfContext::IMPORTANCE,
        );
        assert!((a.x - 1.0).abs() < 2e-3, "{a}");
        let dark = Broken {
            material: rough_glass(0.3),
            defect: Defect::ImportanceAsRadiance,
        };
        assert!(reciprocity(&dark, false).is_err());
        assert!(reciprocity(&rough_glass(0.3), false).is_ok());

        // A reflection that is not symmetric in its directions.
        let lopsided = Broken {
            material: rough_metal(0.3),
            defect: Defect::Asymmetric,
        };
        assert!(reciprocity(&lopsided, false).is_err());
    }

    #[test]
    fn smooth_and_diffuse_materials_pass_every_test() {
        use crate::material::{Conductor, Dielectric};
        let materials = [
            Material::Diffuse(Diffuse::new(Rgb::new(0.9, 0.5, 0.1))),
            Material::Classic(ClassicMaterial {
                dispersion: None,
                reflectivity: 0.3,
                color: Rgb::new(0.2, 0.9, 0.4),
                ..ClassicMaterial::default()
            }),
            Material::Dielectric(Dielectric::clear(1.5)),
            Material::Conductor(Conductor {
                reflectance: Rgb::ONE.into(),
                complex_ior: Some((
                    Rgb::new(0.2, 0.9, 1.1).into(),
                    Rgb::new(3.9, 2.4, 2.2).into(),
                )),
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
        let glass = Material::Dielectric(Dielectric::clear(1.5));
        for theta in [0.0f32, 45.0, 80.0, 120.0, 170.0] {
            let a = albedo(&glass, wo_at(theta), 20_000, BsdfContext::IMPORTANCE);
            assert!((a - Rgb::ONE).abs().max_element() < 1e-6, "{theta}: {a}");
        }
        let mirror = Material::Conductor(Conductor::mirror(Rgb::ONE));
        let a = albedo(&mirror, wo_at(30.0), 1000, BsdfContext::IMPORTANCE);
        assert_eq!(a, Rgb::ONE);
    }
}
