//! Mitsuba's `directional` emitter: parallel light from infinitely far away (a distant sun).

use crate::color::Rgb;
use crate::geometry::Vec3;

/// Parallel light travelling along `direction`, giving the irradiance `irradiance` (W/m²) on a
/// surface facing it. A delta light: it is found only by next-event estimation (a ray that
/// leaves the scene never sees it) and its photons all travel one way.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionalLight {
    /// The unit direction the light travels in (Mitsuba's `direction`: from the light toward
    /// the scene).
    pub direction: Vec3,
    /// Irradiance on a surface normal to the direction, W/m².
    pub irradiance: Rgb,
}
