//! Microfacet normal distributions, after Mitsuba 3's `microfacet.h` (which every rough BSDF of
//! Mitsuba shares, so that ours agree with it to rounding): Beckmann and GGX (Trowbridge–Reitz),
//! isotropic or anisotropic (`alpha_u` along the shading frame's first tangent, `alpha_v` along
//! the second), Smith's separable shadowing–masking, and sampling of either all normals (by
//! `D(m) cos θm`) or only the visible ones (Heitz and d'Eon 2014, by `G1(wi, m) max(0, wi·m)
//! D(m) / cos θi`): for GGX Heitz's 2018 exact routine, for Beckmann Jakob's numerical inversion
//! with three Newton steps.
//!
//! All directions are local (z the macro-surface normal); `wi` is the direction the normal is
//! seen from and must lie above the surface (`z > 0`): callers flip it first.

use crate::geometry::Vec3;
use crate::io::scene::suggest::did_you_mean;
use crate::plugin::{Properties, Read, Site};
use crate::texture::{ScalarValue, TexPoint, Textured};
use std::f32::consts::PI;

/// `1 / √π`.
const INV_SQRT_PI: f32 = 0.564_189_6;

/// The shape of the distribution of microfacet normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetKind {
    /// Beckmann: the slopes of a Gaussian random surface (Mitsuba's default).
    Beckmann,
    /// GGX (Trowbridge–Reitz): long tails, the glow around highlights of worn surfaces.
    Ggx,
}

impl MicrofacetKind {
    /// The kind by Mitsuba's name (`distribution` = "beckmann" or "ggx", any case).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "beckmann" => Some(Self::Beckmann),
            "ggx" => Some(Self::Ggx),
            _ => None,
        }
    }

    /// Mitsuba's name of the kind.
    pub fn name(self) -> &'static str {
        match self {
            Self::Beckmann => "beckmann",
            Self::Ggx => "ggx",
        }
    }
}

/// A microfacet distribution of given roughness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    /// Beckmann or GGX.
    pub kind: MicrofacetKind,
    /// Roughness along the first tangent (for Beckmann the RMS slope), at least 10⁻⁴.
    pub alpha_u: f32,
    /// Roughness along the second tangent, at least 10⁻⁴.
    pub alpha_v: f32,
    /// Whether [`Self::sample`] draws visible normals only (Mitsuba's `sample_visible`,
    /// default true) or all of them.
    pub sample_visible: bool,
}

/// A microfacet distribution whose roughness may be textured (Mitsuba's rough BSDFs take a
/// texture for `alpha`, `alpha_u` and `alpha_v`): the distribution at a point is
/// [`Roughness::at`] its texture coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Roughness {
    /// Beckmann or GGX.
    pub kind: MicrofacetKind,
    /// Roughness along the first tangent.
    pub alpha_u: ScalarValue,
    /// Roughness along the second tangent.
    pub alpha_v: ScalarValue,
    /// Whether visible normals are sampled.
    pub sample_visible: bool,
}

impl Roughness {
    /// The distribution at `uv`.
    #[inline]
    pub fn at(&self, at: TexPoint) -> Microfacet {
        Microfacet {
            sample_visible: self.sample_visible,
            ..Microfacet::new(self.kind, self.alpha_u.eval(at), self.alpha_v.eval(at))
        }
    }

    /// Whether the roughness varies over the surface.
    pub fn is_textured(&self) -> bool {
        self.alpha_u.is_textured() || self.alpha_v.is_textured()
    }

    /// Whether the two roughnesses may differ (so the tangents matter).
    pub fn is_anisotropic(&self) -> bool {
        self.alpha_u != self.alpha_v
    }
}

impl Roughness {
    /// The distribution a rough BSDF's description gives: `distribution` (default
    /// `beckmann`), `alpha` or both `alpha_u` and `alpha_v` (default 0.1; each a number of at
    /// least 0 or a texture), `sample_visible` (default true). `isotropic_only` (Mitsuba's
    /// rough plastic) takes numbers only, and `alpha_u` equal to `alpha_v`.
    pub fn from_properties(p: &Properties, isotropic_only: bool) -> Read<Self> {
        let kind = match p.string("distribution")? {
            None => MicrofacetKind::Beckmann,
            Some((name, at)) => MicrofacetKind::from_name(name).ok_or_else(|| {
                at.problem(format!(
                    "unknown distribution {name:?}{}; Mitsuba has \"beckmann\" and \"ggx\"",
                    did_you_mean(&name.to_ascii_lowercase(), ["beckmann", "ggx"], "`")
                ))
            })?,
        };
        let (given_u, given_v) = (p.has("alpha_u"), p.has("alpha_v"));
        let number = |name: &str| p.number_in(name, 0.1, |a| a >= 0.0, "at least 0");
        let (alpha_u, alpha_v, at) = if given_u || given_v {
            if let Some(a) = p.get("alpha") {
                return Err(a.element.problem(
                    "give either `alpha` or `alpha_u` and `alpha_v`, not both (as Mitsuba requires)",
                ));
            }
            if !(given_u && given_v) {
                let (missing, given) = if given_u {
                    ("alpha_v", "alpha_u")
                } else {
                    ("alpha_u", "alpha_v")
                };
                let g = p.get(given).expect("one of the two is given");
                return Err(g.element.problem(format!(
                    "`{given}` needs `{missing}` too (Mitsuba requires both for an anisotropic \
                     distribution)"
                )));
            }
            if isotropic_only {
                let (u, _) = number("alpha_u")?;
                let (v, _) = number("alpha_v")?;
                if u != v {
                    let a = p.get("alpha_u").expect("anisotropy needs alpha_u");
                    return Err(a.element.problem(format!(
                        "{} does not support an anisotropic distribution (alpha_u {u} ≠ alpha_v \
                         {v}), as in Mitsuba: give one `alpha`",
                        p.owner
                    )));
                }
                (u.into(), v.into(), None)
            } else {
                let (u, at_u) = roughness(p, "alpha_u")?;
                let (v, _) = roughness(p, "alpha_v")?;
                (u, v, at_u)
            }
        } else if isotropic_only {
            // Mitsuba's rough plastic takes a number, not a texture, for its roughness.
            let (a, at) = number("alpha")?;
            (a.into(), a.into(), at)
        } else {
            let (a, at) = roughness(p, "alpha")?;
            (a.clone(), a, at)
        };
        let zero = |a: &ScalarValue| matches!(a, Textured::Constant(v) if *v == 0.0);
        if (zero(&alpha_u) || zero(&alpha_v))
            && let Some(at) = &at
        {
            p.warn(
                at,
                "a microfacet roughness of 0 is taken as 10⁻⁴, as Mitsuba does; the smooth \
                 BSDF (\"conductor\", \"dielectric\", \"plastic\") is the same and faster",
            );
        }
        Ok(Self {
            kind,
            alpha_u,
            alpha_v,
            sample_visible: p.boolean("sample_visible", true)?,
        })
    }

    /// The same distribution with its roughness a constant (it must be: `isotropic_only`
    /// descriptions give numbers).
    pub fn constant(&self) -> Microfacet {
        let constant = |a: &ScalarValue| match a {
            Textured::Constant(v) => *v,
            Textured::Texture(_) => unreachable!("an isotropic-only roughness is a number"),
        };
        Microfacet {
            sample_visible: self.sample_visible,
            ..Microfacet::new(self.kind, constant(&self.alpha_u), constant(&self.alpha_v))
        }
    }
}

/// A textured roughness: a number of at least 0 or a texture (default 0.1).
fn roughness(p: &Properties, name: &str) -> Read<(ScalarValue, Option<Site>)> {
    let (v, at) = p.scalar(name, 0.1)?;
    if let (Textured::Constant(a), Some(at)) = (&v, &at) {
        crate::plugin::check(*a, at, |a| a >= 0.0, "at least 0")?;
    }
    Ok((v, at))
}

impl From<Microfacet> for Roughness {
    fn from(d: Microfacet) -> Self {
        Self {
            kind: d.kind,
            alpha_u: d.alpha_u.into(),
            alpha_v: d.alpha_v.into(),
            sample_visible: d.sample_visible,
        }
    }
}

/// The smallest roughness Mitsuba allows (it clamps smaller ones to this).
pub const MIN_ALPHA: f32 = 1e-4;

impl Microfacet {
    /// A distribution sampling visible normals; roughness below [`MIN_ALPHA`] is clamped to it,
    /// as Mitsuba does.
    pub fn new(kind: MicrofacetKind, alpha_u: f32, alpha_v: f32) -> Self {
        Self {
            kind,
            alpha_u: alpha_u.max(MIN_ALPHA),
            alpha_v: alpha_v.max(MIN_ALPHA),
            sample_visible: true,
        }
    }

    /// The same distribution with every roughness scaled by `factor` (Walter's trick for
    /// sampling all normals through a dielectric).
    pub fn scaled(self, factor: f32) -> Self {
        Self {
            alpha_u: self.alpha_u * factor,
            alpha_v: self.alpha_v * factor,
            ..self
        }
    }

    /// Whether the two roughnesses are equal.
    #[inline]
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// The distribution of normals `D(m)`, per unit solid angle and normalised over projected
    /// area: `∫ D(m) cos θm dωm = 1`. Zero below the surface and where it underflows.
    #[inline]
    pub fn eval(&self, m: Vec3) -> f32 {
        let cos2 = m.z * m.z;
        let (ax, ay) = (m.x / self.alpha_u, m.y / self.alpha_v);
        let result = match self.kind {
            MicrofacetKind::Beckmann => {
                (-(ax * ax + ay * ay) / cos2).exp()
                    / (PI * self.alpha_u * self.alpha_v * cos2 * cos2)
            }
            MicrofacetKind::Ggx => {
                let s = ax * ax + ay * ay + cos2;
                1.0 / (PI * self.alpha_u * self.alpha_v * s * s)
            }
        };
        if result * m.z > 1e-20 && result.is_finite() {
            result
        } else {
            0.0
        }
    }

    /// Smith's shadowing–masking for one direction `v` and microfacet normal `m`: the fraction
    /// of facets of normal `m` that `v` sees. Zero when `v` would see the facet's back.
    #[inline]
    pub fn smith_g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let xy_alpha_2 = (self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2);
        if xy_alpha_2 == 0.0 {
            return 1.0;
        }
        let tan_theta_alpha_2 = xy_alpha_2 / (v.z * v.z);
        match self.kind {
            MicrofacetKind::Beckmann => {
                // The exact Smith Λ of the Beckmann distribution, `a = 1 / (α tan θ)`:
                // Λ = (exp(−a²) / (a √π) − erfc(a)) / 2. Mitsuba evaluates a rational fit of
                // it instead (relative error below 0.35 %, exactly 1 from a = 1.6 on), which
                // its visible-normal sampler, inverting the exact distribution, does not
                // follow: with the fit the density would integrate to 1 − 0.2 % at grazing
                // angles while the samples do not. The exact one keeps sampling and density
                // consistent; it differs from Mitsuba's values by the fit's error.
                let a = 1.0 / f64::from(tan_theta_alpha_2).sqrt();
                if a > 6.0 {
                    return 1.0;
                }
                let lambda =
                    0.5 * ((-a * a).exp() / (a * std::f64::consts::PI.sqrt()) - erfc64(a)).max(0.0);
                (1.0 / (1.0 + lambda)) as f32
            }
            MicrofacetKind::Ggx => 2.0 / (1.0 + (1.0 + tan_theta_alpha_2).sqrt()),
        }
    }

    /// The separable shadowing–masking `G1(wi, m) G1(wo, m)`.
    #[inline]
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.smith_g1(wi, m) * self.smith_g1(wo, m)
    }

    /// The density, per solid angle of normals, with which [`Self::sample`] returns `m` seen
    /// from `wi` (`wi.z > 0`).
    #[inline]
    pub fn pdf(&self, wi: Vec3, m: Vec3) -> f32 {
        let d = self.eval(m);
        if self.sample_visible {
            d * self.smith_g1(wi, m) * wi.dot(m).abs() / wi.z
        } else {
            d * m.z
        }
    }

    /// A microfacet normal seen from `wi` (`wi.z > 0`), from two uniform numbers, with its
    /// density ([`Self::pdf`]).
    pub fn sample(&self, wi: Vec3, u: (f32, f32)) -> (Vec3, f32) {
        if !self.sample_visible {
            return self.sample_all(u);
        }
        // 1. Stretch wi to the configuration of roughness 1.
        let wi_p = Vec3::new(self.alpha_u * wi.x, self.alpha_v * wi.y, wi.z).normalize();
        let (sin_phi, cos_phi) = sincos_phi(wi_p);
        // 2. Sample the slopes of the visible normals of the unit distribution.
        let (sx, sy) = self.sample_visible_11(wi_p.z, u);
        // 3. Rotate back and unstretch.
        let slope_x = (cos_phi * sx - sin_phi * sy) * self.alpha_u;
        let slope_y = (sin_phi * sx + cos_phi * sy) * self.alpha_v;
        // 4. The normal of those slopes.
        let m = Vec3::new(-slope_x, -slope_y, 1.0).normalize();
        let pdf = self.eval(m) * self.smith_g1(wi, m) * wi.dot(m).abs() / wi.z;
        (m, pdf)
    }

    /// A normal drawn in proportion to `D(m) cos θm`, whatever the viewer.
    fn sample_all(&self, u: (f32, f32)) -> (Vec3, f32) {
        let (sin_phi, cos_phi, alpha_2) = if self.is_isotropic() {
            let (s, c) = (2.0 * PI * u.1).sin_cos();
            (s, c, self.alpha_u * self.alpha_u)
        } else {
            let ratio = self.alpha_v / self.alpha_u;
            let tmp = ratio * (2.0 * PI * u.1).tan();
            let cos_phi = (1.0 / (tmp * tmp + 1.0).sqrt()).copysign((u.1 - 0.5).abs() - 0.25);
            let sin_phi = cos_phi * tmp;
            let alpha_2 =
                1.0 / ((cos_phi / self.alpha_u).powi(2) + (sin_phi / self.alpha_v).powi(2));
            (sin_phi, cos_phi, alpha_2)
        };
        let (cos_theta, pdf) = match self.kind {
            MicrofacetKind::Beckmann => {
                let cos_theta = 1.0 / (1.0 - alpha_2 * (1.0 - u.0).ln()).sqrt();
                let cos3 = (cos_theta * cos_theta * cos_theta).max(1e-20);
                let pdf = (1.0 - u.0) / (PI * self.alpha_u * self.alpha_v * cos3);
                (cos_theta, pdf)
            }
            MicrofacetKind::Ggx => {
                let tan2 = alpha_2 * u.0 / (1.0 - u.0);
                let cos_theta = 1.0 / (1.0 + tan2).sqrt();
                let temp = 1.0 + tan2 / alpha_2;
                let cos3 = (cos_theta * cos_theta * cos_theta).max(1e-20);
                let pdf = 1.0 / (PI * self.alpha_u * self.alpha_v * cos3 * temp * temp);
                (cos_theta, pdf)
            }
        };
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let m = Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta);
        (m, pdf)
    }

    /// The slopes of a visible normal of the distribution of roughness 1, seen at `cos θi`.
    fn sample_visible_11(&self, cos_theta_i: f32, u: (f32, f32)) -> (f32, f32) {
        match self.kind {
            MicrofacetKind::Beckmann => {
                // Jakob's inversion of the visible-slope CDF, parameterised in the erf domain.
                let tan_theta_i = (1.0 - cos_theta_i * cos_theta_i).max(0.0).sqrt() / cos_theta_i;
                let cot_theta_i = 1.0 / tan_theta_i;
                let maxval = erf(cot_theta_i);
                let u0 = u.0.clamp(1e-6, 1.0 - 1e-6);
                let u1 = u.1.clamp(1e-6, 1.0 - 1e-6);
                // The analytic solution at θi = π/2, the most nonlinear case, as a start.
                let mut x = maxval - (maxval + 1.0) * erf((-u0.ln()).sqrt());
                let target = u0
                    * (1.0
                        + maxval
                        + INV_SQRT_PI * tan_theta_i * (-cot_theta_i * cot_theta_i).exp());
                for _ in 0..3 {
                    let slope = erfinv(x);
                    let value =
                        1.0 + x + INV_SQRT_PI * tan_theta_i * (-slope * slope).exp() - target;
                    let derivative = 1.0 - slope * tan_theta_i;
                    x -= value / derivative;
                }
                (erfinv(x), erfinv(2.0 * u1 - 1.0))
            }
            MicrofacetKind::Ggx => {
                // Heitz 2018: a uniform point on the disk, squeezed onto the visible half.
                let (px, py) = square_to_disk_concentric(u);
                let s = 0.5 * (1.0 + cos_theta_i);
                let h = (1.0 - px * px).max(0.0).sqrt();
                let py = h + s * (py - h);
                let z = (1.0 - px * px - py * py).max(0.0).sqrt();
                let sin_theta_i = (1.0 - cos_theta_i * cos_theta_i).max(0.0).sqrt();
                let norm = 1.0 / (sin_theta_i * py + cos_theta_i * z);
                ((cos_theta_i * py - sin_theta_i * z) * norm, px * norm)
            }
        }
    }
}

/// `(sin φ, cos φ)` of a direction's azimuth, `(0, 1)` along the normal.
#[inline]
fn sincos_phi(v: Vec3) -> (f32, f32) {
    let r2 = v.x * v.x + v.y * v.y;
    if r2 <= 0.0 {
        return (0.0, 1.0);
    }
    let inv = 1.0 / r2.sqrt();
    ((v.y * inv).clamp(-1.0, 1.0), (v.x * inv).clamp(-1.0, 1.0))
}

/// Shirley and Chiu's concentric map of the unit square onto the unit disk.
fn square_to_disk_concentric(u: (f32, f32)) -> (f32, f32) {
    let r1 = 2.0 * u.0 - 1.0;
    let r2 = 2.0 * u.1 - 1.0;
    if r1 == 0.0 && r2 == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if r1.abs() > r2.abs() {
        (r1, 0.25 * PI * (r2 / r1))
    } else {
        (r2, 0.5 * PI - 0.25 * PI * (r1 / r2))
    };
    let (s, c) = phi.sin_cos();
    (r * c, r * s)
}

/// The error function, to about 1.2·10⁻⁷ (from [`erfc64`]).
pub(crate) fn erf(x: f32) -> f32 {
    let x = f64::from(x);
    (1.0 - erfc64(x.abs())).copysign(x) as f32
}

/// The complementary error function for `z ≥ 0`, with a relative error below 1.2·10⁻⁷ at every
/// `z` (Numerical Recipes' Chebyshev fit), so that small tails keep their digits.
fn erfc64(z: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    t * poly.exp()
}

/// The inverse error function on (−1, 1) (Giles 2010, single precision, polished by two Newton
/// steps in double precision).
pub(crate) fn erfinv(x: f32) -> f32 {
    let x = f64::from(x.clamp(-1.0 + 1e-7, 1.0 - 1e-7));
    let w = -((1.0 - x) * (1.0 + x)).ln();
    let p = if w < 5.0 {
        let w = w - 2.5;
        [
            3.432_739_39e-07,
            -3.523_387_7e-06,
            -4.391_506_54e-06,
            0.000_218_580_87,
            -0.001_253_725_03,
            -0.004_177_681_64,
            0.246_640_727,
            1.501_409_41,
        ]
        .iter()
        .fold(2.810_226_36e-08, |p, c| c + p * w)
    } else {
        let w = w.sqrt() - 3.0;
        [
            0.000_100_950_558,
            0.001_349_343_22,
            -0.003_673_428_44,
            0.005_739_507_73,
            -0.007_622_461_3,
            0.009_438_870_47,
            1.001_674_06,
            2.832_976_82,
        ]
        .iter()
        .fold(-0.000_200_214_257, |p, c| c + p * w)
    };
    let mut y = p * x;
    for _ in 0..2 {
        let erf = (1.0 - erfc64(y.abs())).copysign(y);
        y -= (erf - x) / (2.0 / std::f64::consts::PI.sqrt() * (-y * y).exp());
    }
    y as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testing::chi_square_of;
    use crate::sampling::Rng;

    fn kinds() -> Vec<Microfacet> {
        let mut out = Vec::new();
        for kind in [MicrofacetKind::Beckmann, MicrofacetKind::Ggx] {
            for (au, av) in [(0.1, 0.1), (0.5, 0.5), (1.0, 1.0), (0.1, 0.4), (0.6, 0.15)] {
                out.push(Microfacet::new(kind, au, av));
            }
        }
        out
    }

    /// `∫ f(m) dωm` over the upper hemisphere, on a grid dense near the pole (θ = π/2 · s²),
    /// which narrow distributions need.
    fn hemisphere_integral(f: impl Fn(Vec3) -> f64) -> f64 {
        let (ns, np) = (1200, 360);
        let mut sum = 0.0;
        for i in 0..ns {
            let s = (i as f64 + 0.5) / ns as f64;
            let theta = std::f64::consts::FRAC_PI_2 * s * s;
            let dtheta = std::f64::consts::PI * s / ns as f64;
            let (st, ct) = theta.sin_cos();
            for j in 0..np {
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / np as f64;
                let m = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                sum += f(m) * st * dtheta * 2.0 * std::f64::consts::PI / np as f64;
            }
        }
        sum
    }

    #[test]
    fn distributions_integrate_to_one_over_projected_area() {
        for d in kinds() {
            let projected = hemisphere_integral(|m| f64::from(d.eval(m)) * f64::from(m.z));
            assert!(
                (projected - 1.0).abs() < 2e-3,
                "{d:?}: ∫ D cos = {projected}"
            );
        }
        // The test tells: the distribution without its cos⁴ (Beckmann) or with the wrong
        // normalisation is off by far more.
        let d = Microfacet::new(MicrofacetKind::Ggx, 0.5, 0.5);
        let wrong = hemisphere_integral(|m| f64::from(d.eval(m)));
        assert!((wrong - 1.0).abs() > 0.05, "{wrong}");
    }

    #[test]
    fn visible_normal_densities_integrate_to_one() {
        // ∫ G1(wi, m) max(0, wi·m) D(m) / cos θi dωm = 1 is what makes Smith's G1 the right one
        // for D (to the accuracy of the quadrature).
        for d in kinds() {
            for theta in [0.0f32, 30.0, 60.0, 80.0, 89.0] {
                let t = theta.to_radians();
                let wi = Vec3::new(t.sin() * 0.6, t.sin() * 0.8, t.cos());
                let total = hemisphere_integral(|m| f64::from(d.pdf(wi, m)));
                assert!(
                    (total - 1.0).abs() < 2e-3,
                    "{d:?} at {theta}°: ∫ pdf = {total}"
                );
            }
        }
        // Without shadowing–masking the visible density would not be one at grazing angles.
        let d = Microfacet::new(MicrofacetKind::Ggx, 0.5, 0.5);
        let t = 80f32.to_radians();
        let wi = Vec3::new(t.sin(), 0.0, t.cos());
        let unmasked = hemisphere_integral(|m| f64::from(d.eval(m) * wi.dot(m).max(0.0) / wi.z));
        assert!(unmasked > 1.1, "{unmasked}");
    }

    #[test]
    fn sampled_normals_follow_the_density() {
        for visible in [true, false] {
            for (i, base) in kinds().into_iter().enumerate() {
                let d = Microfacet {
                    sample_visible: visible,
                    ..base
                };
                for theta in [0.0f32, 45.0, 80.0] {
                    let t = theta.to_radians();
                    let wi = Vec3::new(t.sin() * 0.8, -t.sin() * 0.6, t.cos());
                    let mut rng = Rng::for_item(i as u64, 90 + theta as u64, u64::from(visible));
                    let mut sample = || {
                        let (m, pdf) = d.sample(wi, (rng.next_f32(), rng.next_f32()));
                        let want = d.pdf(wi, m);
                        assert!(
                            (pdf - want).abs() <= 2e-3 * want.max(1e-3),
                            "{d:?}: sampled pdf {pdf} vs {want}"
                        );
                        Some(m)
                    };
                    let chi = chi_square_of(&|m| d.pdf(wi, m), &mut sample, 100_000);
                    assert!(chi.p_value > 1e-4, "{d:?} at {theta}°: {chi:?}");
                }
            }
        }
    }

    #[test]
    fn beckmann_shadowing_is_what_mitsubas_fit_approximates() {
        // Mitsuba's rational fit of the Beckmann G1, against which the exact one must stay
        // within the fit's stated error (0.35 %).
        let fit = |a: f32| {
            if a >= 1.6 {
                1.0
            } else {
                (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
            }
        };
        let d = Microfacet::new(MicrofacetKind::Beckmann, 1.0, 1.0);
        let mut worst = 0.0f32;
        for i in 1..400 {
            let theta = (i as f32 / 400.0) * std::f32::consts::FRAC_PI_2;
            let v = Vec3::new(theta.sin(), 0.0, theta.cos());
            let exact = d.smith_g1(v, Vec3::Z);
            let a = 1.0 / theta.tan();
            worst = worst.max((exact / fit(a) - 1.0).abs());
        }
        assert!(worst < 3.5e-3, "{worst}");
        assert!(worst > 1e-4, "the two are not the same function: {worst}");
    }

    #[test]
    fn the_error_function_and_its_inverse_agree() {
        // erf(0.5) = 0.5204998778, erf(1) = 0.8427007929, erf(2) = 0.9953222650.
        assert!((erf(0.5) - 0.520_499_9).abs() < 2e-7);
        assert!((erf(1.0) - 0.842_700_8).abs() < 2e-7);
        assert!((erf(-2.0) + 0.995_322_3).abs() < 2e-7);
        for x in [-0.999f32, -0.7, -0.1, 0.0, 0.3, 0.9, 0.9999] {
            let y = erfinv(x);
            assert!((erf(y) - x).abs() < 1e-6, "{x}: erf({y}) = {}", erf(y));
        }
    }
}
