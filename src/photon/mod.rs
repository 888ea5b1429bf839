//! The photon pass and what it leaves behind: stored photons, the kd-tree over them, the
//! illumination maps of planes, and the density estimates the camera pass reads.

pub mod aim;
pub mod caustic;
pub mod estimate;
mod fate;
pub mod grid;
pub mod illumination;
pub mod map;
pub mod record;
pub mod spectral;
pub mod store;
pub mod trace;

use crate::color::Rgb;
use crate::geometry::Vec3;

/// A photon stored where it landed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Photon {
    /// Where it landed.
    pub position: Vec3,
    /// The direction it was travelling in (unit, pointing into the surface).
    pub direction: Vec3,
    /// Its energy (RGB).
    pub power: Rgb,
}
