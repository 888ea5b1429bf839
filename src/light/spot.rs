//! The spot light (Mitsuba's `spot`): a cone of light from a point.

use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};

/// A spot light with Mitsuba's `spot` convention: full intensity inside `beam_width`, a linear
/// falloff in angle out to `cutoff`, nothing beyond.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotLight {
    /// Position in world space.
    pub position: Vec3,
    /// Frame whose `n` axis is the direction the spot points in.
    pub frame: Frame,
    /// Radiant intensity on the axis, W/sr.
    pub intensity: Rgb,
    /// Half-angle of the cone beyond which nothing is emitted, radians.
    pub cutoff: f32,
    /// Half-angle within which the intensity is full, radians (at most `cutoff`).
    pub beam_width: f32,
}

impl SpotLight {
    /// The fraction of the axis intensity emitted at `cos_theta` from the axis.
    #[inline]
    pub fn falloff(&self, cos_theta: f32) -> f32 {
        let cos_cutoff = self.cutoff.cos();
        if cos_theta <= cos_cutoff {
            return 0.0;
        }
        if cos_theta >= self.beam_width.cos() {
            return 1.0;
        }
        let angle = cos_theta.clamp(-1.0, 1.0).acos();
        ((self.cutoff - angle) / (self.cutoff - self.beam_width).max(1e-9)).clamp(0.0, 1.0)
    }

    /// Emitted flux: `I ∫ falloff dω` over the cone, which for the linear falloff in angle is
    /// integrated numerically once here.
    pub fn flux(&self) -> Rgb {
        const STEPS: usize = 256;
        let mut integral = 0.0f64;
        let step = self.cutoff as f64 / STEPS as f64;
        for i in 0..STEPS {
            let theta = (i as f64 + 0.5) * step;
            integral += self.falloff(theta.cos() as f32) as f64 * theta.sin() * step;
        }
        self.intensity * (2.0 * std::f64::consts::PI * integral) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    #[test]
    fn spot_falloff_is_full_inside_the_beam_and_zero_past_the_cutoff() {
        let spot = SpotLight {
            position: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            intensity: Rgb::ONE,
            cutoff: 20f32.to_radians(),
            beam_width: 15f32.to_radians(),
        };
        assert_eq!(spot.falloff(10f32.to_radians().cos()), 1.0);
        assert_eq!(spot.falloff(25f32.to_radians().cos()), 0.0);
        let mid = spot.falloff(17.5f32.to_radians().cos());
        assert!((mid - 0.5).abs() < 1e-3, "{mid}");
    }

    #[test]
    fn spot_flux_matches_the_closed_form_for_a_hard_edge() {
        // With beam width = cutoff the spot is a uniform cone: flux 2πI(1 − cos cutoff).
        let cutoff = 30f32.to_radians();
        let spot = SpotLight {
            position: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            intensity: Rgb::ONE,
            cutoff,
            beam_width: cutoff,
        };
        let exact = 2.0 * PI * (1.0 - cutoff.cos());
        assert!((spot.flux().x - exact).abs() / exact < 1e-2);
    }
}
