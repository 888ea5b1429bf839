//! What sampling a medium returns: a free-flight distance ([`FreeFlight`]) and a scattered
//! direction ([`PhaseSample`]). Their own file, below the media and phase functions that
//! return them.

use crate::color::Rgb;
use crate::geometry::Vec3;

/// The outcome of free-flight sampling along a ray ([`super::Medium::sample_distance`]).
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

/// A sampled direction of a phase function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseSample {
    /// The new direction of travel (unit).
    pub d_out: Vec3,
    /// Its solid-angle density, which is also the phase function's value (both are sampled
    /// exactly), so the sample's weight is 1.
    pub pdf: f32,
}
