//! What sampling a light returns, in the two directions light is followed: toward a light
//! from a point of the scene ([`LightSample`], pbrt-v4's `SampleLi`, Mitsuba's
//! `sample_direction`) and out of a light into the scene ([`EmissionSample`], pbrt-v4's
//! `SampleLe`, Mitsuba's `sample_ray`), with the densities an estimator weighing several
//! techniques needs.
//!
//! Densities of delta components (the position of a point, spot or projector light; the
//! direction of a directional light) are reported as 1 with the component's delta flag set,
//! both by the samplers and by [`crate::light::Light::pdf_emission`], so the two agree; an
//! estimator treats a flagged density as a Dirac's weight, never as a number to compare.

use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};

/// One sampled point on a light, seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// The point on the light; for a light at infinity, a point one unit along `wi` (shadow
    /// rays toward it go on forever: use [`LightSample::shadow_ray`]).
    pub point: Vec3,
    /// The light's outward normal there (area lights; zero for the others).
    pub normal: Vec3,
    /// Unit direction from the shading point towards it.
    pub wi: Vec3,
    /// Distance to it (infinite for lights at infinity).
    pub distance: f32,
    /// What arrives along `wi`: the radiance from an area light or a light at infinity; for
    /// a delta light, its intensity / distance² (point, spot, projector) or its irradiance
    /// (directional), the weight of the Dirac.
    pub radiance: Rgb,
    /// Incident radiance divided by the solid-angle density of the sample (for a point or spot
    /// light, intensity / distance²; for a directional light, its irradiance): what the BSDF
    /// term multiplies.
    pub contribution: Rgb,
    /// The solid-angle density of the sample, or 0 for a delta light (a point, a spot, a
    /// projector or a direction), which BSDF sampling can never hit, so it needs no weighing.
    pub pdf: f32,
    /// Whether the light is a delta light (one direction from every point).
    pub delta: bool,
}

impl LightSample {
    /// The shadow ray from the surface point `from` (geometric normal `normal`) toward the
    /// sample, with the distance within which an occluder blocks it (infinite for lights at
    /// infinity).
    #[inline]
    pub fn shadow_ray(&self, from: Vec3, normal: Vec3) -> (Ray, f32) {
        if self.distance.is_finite() {
            Ray::spawn_to(from, normal, self.point)
        } else {
            (Ray::spawn(from, normal, self.wi), f32::INFINITY)
        }
    }

    /// Where the sample met the light, for [`crate::light::Light::pdf_li`].
    pub fn seen(&self) -> LightPoint {
        if self.distance.is_finite() {
            LightPoint::Surface {
                point: self.point,
                normal: self.normal,
            }
        } else {
            LightPoint::Direction(self.wi)
        }
    }

    /// A delta light's sample at `point`, `distance` away along `wi`, of the given weight.
    #[inline]
    pub(crate) fn delta(point: Vec3, wi: Vec3, distance: f32, weight: Rgb) -> Self {
        Self {
            point,
            normal: Vec3::ZERO,
            wi,
            distance,
            radiance: weight,
            contribution: weight,
            pdf: 0.0,
            delta: true,
        }
    }

    /// A sample of a light at infinity in the direction `wi` from `at`.
    #[inline]
    pub(crate) fn at_infinity(
        at: Vec3,
        wi: Vec3,
        radiance: Rgb,
        contribution: Rgb,
        pdf: f32,
    ) -> Self {
        Self {
            point: at + wi,
            normal: Vec3::ZERO,
            wi,
            distance: f32::INFINITY,
            radiance,
            contribution,
            pdf,
            delta: false,
        }
    }
}

/// Where a ray from a shading point meets a light, for the density of that direction
/// ([`crate::light::Light::pdf_li`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightPoint {
    /// A point of an area light's surface, with its outward normal.
    Surface {
        /// The point.
        point: Vec3,
        /// The surface's outward normal there.
        normal: Vec3,
    },
    /// The unit direction toward a light at infinity.
    Direction(Vec3),
}

/// A ray leaving a light: where it starts, where it goes, what it carries and with what
/// densities it was drawn.
#[derive(Clone, Copy, Debug)]
pub struct EmissionSample {
    /// The ray (from an area light's surface, spawned off it; from a light at infinity, from
    /// its entry point outside the scene's sphere).
    pub ray: Ray,
    /// The emitting point: the light's position, the point on its surface, or the entry point.
    pub point: Vec3,
    /// The light's outward normal at `point` (area lights), or the ray's direction.
    pub normal: Vec3,
    /// What leaves along the ray: radiance (area lights, W/(m²·sr); lights at infinity, the
    /// radiance from the opposite direction), intensity (point, spot, projector, W/sr), or
    /// irradiance (directional, W/m²).
    pub radiance: Rgb,
    /// The cosine between the ray and the emitting surface's normal (area lights; 1 for the
    /// others, whose entry disc faces the ray).
    pub cos: f32,
    /// Density of `point`: per unit area (area lights, the entry disc), or 1 for a delta
    /// position (point, spot, projector).
    pub pdf_position: f32,
    /// Density of the direction per unit solid angle, or 1 for a delta direction (directional).
    pub pdf_direction: f32,
    /// Whether the position is a Dirac (point, spot, projector).
    pub delta_position: bool,
    /// Whether the direction is a Dirac (directional).
    pub delta_direction: bool,
    /// The factors of `radiance · cos / (pdf_position · pdf_direction)` as the photon tracer
    /// has always computed them, so that the photons' power keeps every bit.
    pub(crate) share: Share,
    /// Whether a photon of zero power is dropped (spots and projectors always dropped theirs;
    /// the others trace them, and the physically based tracer stores them).
    pub(crate) drops_dark: bool,
}

impl EmissionSample {
    /// The flux one of `photons` such samples carries, `radiance · cos / (pdf_position ·
    /// pdf_direction · photons)`; `None` for the samples the photon tracer has always
    /// dropped as dark (a spot's or projector's ray whose power is zero).
    #[inline]
    pub fn power(&self, photons: u64) -> Option<Rgb> {
        let n = photons as f32;
        let power = match self.share {
            Share::Ratio {
                numerator,
                denominator,
            } => self.radiance * (numerator / (denominator * n)),
            Share::Whole(flux) => flux / n,
        };
        (!self.drops_dark || power.max_element() > 0.0).then_some(power)
    }

    /// The flux this sample estimates alone (its [`EmissionSample::power`] as one photon):
    /// the mean over samples is the light's flux.
    pub fn flux(&self) -> Rgb {
        self.power(1).unwrap_or(Rgb::ZERO)
    }
}

/// How a sample's photon power is computed: `radiance · (numerator / (denominator · n))`, or
/// a flux already weighed, divided by `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Share {
    /// `radiance · (numerator / (denominator · n))`.
    Ratio {
        /// `cos / pdf_position / pdf_direction` where that is a product of factors.
        numerator: f32,
        /// A density left to divide by (1 where there is none).
        denominator: f32,
    },
    /// The flux of the whole light carried by this one sample.
    Whole(Rgb),
}

impl Share {
    /// `radiance · (numerator / n)`.
    pub(crate) fn times(numerator: f32) -> Self {
        Share::Ratio {
            numerator,
            denominator: 1.0,
        }
    }
}

/// The densities [`crate::light::Light::pdf_emission`] reports for a ray leaving a light (see
/// [`EmissionSample`] for their measures and the delta conventions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissionPdf {
    /// Density of the emitting point (per area, or 1 for a delta position).
    pub position: f32,
    /// Density of the direction (per solid angle, or 1 for a delta direction).
    pub direction: f32,
}

impl EmissionSample {
    /// A ray from the light's position `position` along `dir`, carrying the intensity
    /// `intensity`, `dir` drawn with a density `1 / solid_angle` (point, spot and projector
    /// lights, over their own directions or aimed by a projection map).
    #[inline]
    pub(crate) fn from_point(
        position: Vec3,
        dir: Vec3,
        intensity: Rgb,
        solid_angle: f32,
        drops_dark: bool,
    ) -> Self {
        Self {
            ray: Ray::new(position, dir),
            point: position,
            normal: dir,
            radiance: intensity,
            cos: 1.0,
            pdf_position: 1.0,
            pdf_direction: 1.0 / solid_angle,
            delta_position: true,
            delta_direction: false,
            share: Share::times(solid_angle),
            drops_dark,
        }
    }

    /// A ray entering the scene at `origin` along `d` from a light at infinity, `origin`
    /// drawn from the entry disc with density `1 / area`, carrying `radiance` (drawn with the
    /// solid-angle density `pdf_direction`) or, for a delta direction, the irradiance.
    #[inline]
    pub(crate) fn from_infinity(
        origin: Vec3,
        d: Vec3,
        radiance: Rgb,
        area: f32,
        pdf_direction: Option<f32>,
    ) -> Self {
        Self {
            ray: Ray::new(origin, d),
            point: origin,
            normal: d,
            radiance,
            cos: 1.0,
            pdf_position: 1.0 / area,
            pdf_direction: pdf_direction.unwrap_or(1.0),
            delta_position: false,
            delta_direction: pdf_direction.is_none(),
            share: match pdf_direction {
                Some(pdf) => Share::Ratio {
                    numerator: area,
                    denominator: pdf,
                },
                None => Share::times(area),
            },
            drops_dark: false,
        }
    }
}
