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

pub mod henyey_greenstein;
pub mod homogeneous;
pub mod isotropic;
pub mod phase;

pub use henyey_greenstein::HenyeyGreenstein;
pub use homogeneous::Homogeneous;
pub use phase::{PhaseFunction, PhaseSample};

use crate::color::Rgb;

/// A participating medium (the closed set of kinds).
#[derive(Clone, Debug, PartialEq)]
pub enum Medium {
    /// Constant coefficients everywhere (Mitsuba's `homogeneous`).
    Homogeneous(Homogeneous),
}

/// The outcome of free-flight sampling along a ray ([`Medium::sample_distance`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFlight {
    /// The distance to the scattering, or the segment's length when the ray passed through.
    pub distance: f32,
    /// Whether the ray scatters in the medium at `distance` (else it reaches the segment's end).
    pub scattered: bool,
    /// The path weight of the outcome: transmittance (times σs at a scattering) over the
    /// density of having sampled it.
    pub weight: Rgb,
}

impl Medium {
    /// The fraction of light that crosses `distance` of the medium, per channel (1 in a
    /// channel that does not attenuate, even over an infinite distance).
    #[inline]
    pub fn transmittance(&self, distance: f32) -> Rgb {
        match self {
            Medium::Homogeneous(m) => m.transmittance(distance),
        }
    }

    /// Free-flight sampling along a segment of length `t_max` (infinite where the ray leaves
    /// the scene), from a uniform number for the channel and one for the distance.
    #[inline]
    pub fn sample_distance(&self, t_max: f32, u_channel: f32, u: f32) -> FreeFlight {
        match self {
            Medium::Homogeneous(m) => m.sample_distance(t_max, u_channel, u),
        }
    }

    /// The medium's phase function.
    #[inline]
    pub fn phase(&self) -> &PhaseFunction {
        match self {
            Medium::Homogeneous(m) => &m.phase,
        }
    }

    /// Whether the medium neither absorbs nor scatters (every extinction zero): it changes no
    /// image.
    pub fn is_void(&self) -> bool {
        match self {
            Medium::Homogeneous(m) => m.sigma_t.max_element() <= 0.0,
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
