//! The Henyey–Greenstein phase function (Mitsuba's `hg`):
//! `p(cos θ) = (1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2})`, θ the angle between the directions
//! of travel before and after, so `g > 0` scatters forward (fog, water), `g < 0` back, `g = 0`
//! is isotropic. Sampled exactly by inverting its cumulative distribution in `cos θ`.
//!
#![doc = include_str!("henyey_greenstein.md")]

use super::sample::PhaseSample;
use crate::geometry::{Frame, Vec3};

/// The parameter table of `hg` ([`crate::plugin::medium`]).
///
#[doc = include_str!("henyey_greenstein.md")]
pub const PARAMETERS: &str = include_str!("henyey_greenstein.md");

/// Henyey–Greenstein scattering of asymmetry `g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HenyeyGreenstein {
    /// The mean cosine of the scattering angle, in (−1, 1).
    pub g: f32,
}

impl HenyeyGreenstein {
    /// Mitsuba's default asymmetry.
    pub const DEFAULT_G: f32 = 0.8;

    /// The phase function of asymmetry `g` (in (−1, 1)).
    pub fn new(g: f32) -> Self {
        Self { g }
    }

    /// The value at the cosine of the scattering angle.
    #[inline]
    pub fn eval(&self, cos_theta: f32) -> f32 {
        let g = self.g;
        let denom = 1.0 + g * g - 2.0 * g * cos_theta;
        (1.0 - g * g) / (4.0 * std::f32::consts::PI * denom * denom.max(0.0).sqrt())
    }

    /// A direction of travel after scattering light that travelled along `d_in`.
    #[inline]
    pub fn sample(&self, d_in: Vec3, u: (f32, f32)) -> PhaseSample {
        let g = self.g;
        let cos_theta = if g.abs() < 1e-3 {
            1.0 - 2.0 * u.0
        } else {
            let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u.0);
            (1.0 + g * g - s * s) / (2.0 * g)
        }
        .clamp(-1.0, 1.0);
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let phi = 2.0 * std::f32::consts::PI * u.1;
        let local = Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
        let d_out = Frame::from_normal(d_in).to_world(local).normalize();
        PhaseSample {
            d_out,
            pdf: self.eval(cos_theta),
        }
    }
}
