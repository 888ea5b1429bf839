//! A coefficient that may vary in space: a constant (Mitsuba's `constvolume`, or a plain
//! `<float>`/`<rgb>`) or a grid ([`GridVolume`], Mitsuba's `gridvolume`).

use super::grid::GridVolume;
use crate::color::Rgb;
use crate::geometry::{Aabb, Vec3};
use std::sync::Arc;

/// A coefficient of a medium, in space.
#[derive(Clone, Debug, PartialEq)]
pub enum Volume {
    /// The same everywhere.
    Constant(Rgb),
    /// A grid, zero outside its box.
    Grid(Arc<GridVolume>),
}

impl Volume {
    /// The value at the world point `p`.
    #[inline]
    pub fn eval(&self, p: Vec3) -> Rgb {
        match self {
            Volume::Constant(c) => *c,
            Volume::Grid(g) => g.eval(p),
        }
    }

    /// The largest value of each channel anywhere.
    pub fn max(&self) -> Rgb {
        match self {
            Volume::Constant(c) => *c,
            Volume::Grid(g) => g.max(),
        }
    }

    /// The box outside which the value is zero (`None`: unbounded).
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Volume::Constant(_) => None,
            Volume::Grid(g) => Some(g.bounds()),
        }
    }
}
