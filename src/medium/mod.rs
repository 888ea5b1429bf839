//! Participating media: what fills the space between surfaces (fog, murky water, smoke), as
//! Mitsuba 3 defines them — a medium kind ([`Medium`], one file per kind) with a phase function
//! ([`PhaseFunction`], one file per kind) — and where they are (a shape's `interior` and
//! `exterior`, [`MediumInterface`], and the camera's).
//!
//! A medium attenuates light along a segment (its transmittance, `exp(−σt·d)` per colour channel
//! for a homogeneous one) and scatters a fraction `σs/σt` (the albedo) of what it stops, in
//! directions its phase function gives. The integrators see it through two operations:
//! [`Medium::transmittance`] (for shadow rays) and [`Medium::sample_distance`] (free-flight
//! sampling: where along a ray the next scattering happens, or that none does before the next
//! surface), both per channel, so that RGB coefficients are read as Mitsuba's RGB variants read
//! them.

pub mod grid;
pub mod henyey_greenstein;
pub mod heterogeneous;
pub mod homogeneous;
pub mod isotropic;
pub mod phase;
pub mod sample;
pub mod volume;

pub use henyey_greenstein::HenyeyGreenstein;
pub use heterogeneous::Heterogeneous;
pub use homogeneous::Homogeneous;
pub use phase::PhaseFunction;
pub use sample::{FreeFlight, PhaseSample};
pub use volume::Volume;

use crate::color::Rgb;
use crate::geometry::Ray;
use crate::sampling::Rng;

/// A participating medium (the closed set of kinds).
#[derive(Clone, Debug, PartialEq)]
pub enum Medium {
    /// Constant coefficients everywhere (Mitsuba's `homogeneous`).
    Homogeneous(Homogeneous),
    /// Coefficients that vary in space (Mitsuba's `heterogeneous`).
    Heterogeneous(Box<Heterogeneous>),
}

impl Medium {
    /// The fraction of light that crosses the first `distance` of `ray` in the medium, per
    /// channel (1 in a channel that does not attenuate, even over an infinite distance): exact
    /// for a homogeneous medium, an unbiased estimate (ratio tracking, from `rng`) for a
    /// heterogeneous one.
    #[inline]
    pub fn transmittance(&self, ray: &Ray, distance: f32, rng: &mut Rng) -> Rgb {
        match self {
            Medium::Homogeneous(m) => m.transmittance(distance),
            Medium::Heterogeneous(m) => m.transmittance(ray, distance, rng),
        }
    }

    /// Free-flight sampling along the first `t_max` of `ray` (infinite where the ray leaves
    /// the scene), from `rng`.
    #[inline]
    pub fn sample_distance(&self, ray: &Ray, t_max: f32, rng: &mut Rng) -> FreeFlight {
        match self {
            Medium::Homogeneous(m) => m.sample_distance(t_max, rng.next_f32(), rng.next_f32()),
            Medium::Heterogeneous(m) => m.sample_distance(ray, t_max, rng),
        }
    }

    /// The scattering coefficient `σs` at `p`, per channel (what a volume photon's power is
    /// divided by, `vcm/medium_photons.rs`).
    #[inline]
    pub fn sigma_s_at(&self, p: crate::geometry::Vec3) -> Rgb {
        match self {
            Medium::Homogeneous(m) => m.sigma_s(),
            Medium::Heterogeneous(m) => m.sigma_s_at(p),
        }
    }

    /// Whether scatterings in the medium sample the lights (Mitsuba's `sample_emitters`).
    #[inline]
    pub fn samples_emitters(&self) -> bool {
        match self {
            Medium::Homogeneous(m) => m.sample_emitters,
            Medium::Heterogeneous(m) => m.sample_emitters,
        }
    }

    /// The medium's phase function.
    #[inline]
    pub fn phase(&self) -> &PhaseFunction {
        match self {
            Medium::Homogeneous(m) => &m.phase,
            Medium::Heterogeneous(m) => &m.phase,
        }
    }

    /// Whether the medium neither absorbs nor scatters (every extinction zero): it changes no
    /// image.
    pub fn is_void(&self) -> bool {
        match self {
            Medium::Homogeneous(m) => m.sigma_t.max_element() <= 0.0,
            Medium::Heterogeneous(m) => m.majorant() <= 0.0,
        }
    }
}

/// The media on the two sides of a shape's surface, by index into
/// [`Scene::media`](crate::scene::Scene::media): `interior` behind the outward normal,
/// `exterior` in front of it. A shape with neither changes no medium where a ray crosses it
/// (Mitsuba's "no medium transition"); with one, crossing into the other side means vacuum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MediumInterface {
    /// The medium inside (behind the outward normal).
    pub interior: Option<u32>,
    /// The medium outside.
    pub exterior: Option<u32>,
}

impl MediumInterface {
    /// Whether crossing the surface changes the medium (some side has one).
    #[inline]
    pub fn is_transition(&self) -> bool {
        self.interior.is_some() || self.exterior.is_some()
    }

    /// The medium a ray along `dir` is in after crossing (or leaving) a surface whose outward
    /// geometric normal is `normal`, when it was in `current` before: the interior when it goes
    /// in, the exterior when it goes out, `current` where the surface is no transition.
    #[inline]
    pub fn after(
        &self,
        current: Option<u32>,
        dir: crate::geometry::Vec3,
        normal: crate::geometry::Vec3,
    ) -> Option<u32> {
        if !self.is_transition() {
            return current;
        }
        if dir.dot(normal) < 0.0 {
            self.interior
        } else {
            self.exterior
        }
    }
}
