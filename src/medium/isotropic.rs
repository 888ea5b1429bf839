//! The isotropic phase function (Mitsuba's `isotropic`): every direction alike, `1/(4π)`. It
//! takes no parameters.

use super::sample::PhaseSample;
use crate::sampling::uniform_sphere;

/// Its value, per steradian.
pub const VALUE: f32 = 1.0 / (4.0 * std::f32::consts::PI);

/// A uniform direction on the sphere.
#[inline]
pub fn sample(u: (f32, f32)) -> PhaseSample {
    PhaseSample {
        d_out: uniform_sphere(u.0, u.1),
        pdf: VALUE,
    }
}
