//! Synthetic photon sets shaped like the ones a photon pass stores, for benchmarks and tests of
//! the photon map (`benches/photon_map.rs`, the map's tests).
//!
//! Photons land on surfaces, so their positions are (nearly) two-dimensional, and caustics
//! concentrate them: the plane workload mixes a bright Gaussian spot with a uniform disc.

use crate::geometry::Vec3;
use crate::photon::Photon;
use crate::sampling::{Rng, uniform_sphere};
use rayon::prelude::*;
use std::f32::consts::TAU;

/// A photon distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Workload {
    /// On the plane y = 0 (up to rounding-sized noise, 1e-6): half in a Gaussian spot (σ = 0.05
    /// around (0.3, 0, 0.2)), half uniform over the unit disc, like a caustic under a lens.
    PlaneCaustic,
    /// Uniform over the unit sphere's surface.
    Sphere,
}

impl Workload {
    /// A short name for benchmark ids.
    pub fn name(self) -> &'static str {
        match self {
            Self::PlaneCaustic => "plane",
            Self::Sphere => "sphere",
        }
    }

    /// Point `i` of the stream `seed`.
    pub fn point(self, seed: u64, i: u64) -> Vec3 {
        let mut rng = Rng::for_item(seed, 0x70_6d_61_70, i);
        let (u, v, w) = (rng.next_f32(), rng.next_f32(), rng.next_f32());
        match self {
            Self::PlaneCaustic => {
                let noise = (w - 0.5) * 2e-6;
                if i % 2 == 0 {
                    // Box-Muller.
                    let r = 0.05 * (-2.0 * (1.0 - u).ln()).sqrt();
                    let phi = TAU * v;
                    Vec3::new(0.3 + r * phi.cos(), noise, 0.2 + r * phi.sin())
                } else {
                    let r = u.sqrt();
                    let phi = TAU * v;
                    Vec3::new(r * phi.cos(), noise, r * phi.sin())
                }
            }
            Self::Sphere => uniform_sphere(u, v),
        }
    }

    /// `n` photons of stream `seed`, travelling down with unit power.
    pub fn photons(self, n: usize, seed: u64) -> Vec<Photon> {
        (0..n as u64)
            .into_par_iter()
            .map(|i| Photon {
                position: self.point(seed, i),
                direction: Vec3::NEG_Y,
                power: Vec3::ONE,
            })
            .collect()
    }

    /// `n` query points from the same distribution (another stream than the photons').
    pub fn queries(self, n: usize, seed: u64) -> Vec<Vec3> {
        (0..n as u64)
            .into_par_iter()
            .map(|i| self.point(seed ^ 0x5155_4552_5953, i))
            .collect()
    }

    /// The points of [`Self::queries`] in the order a renderer asks for them: sorted along a
    /// Z-order (Morton) curve, so that consecutive queries are near each other, as those of
    /// neighbouring pixels in a tile are. Random order measures a cold cache on every query;
    /// this one measures the lookups of a camera pass.
    pub fn coherent_queries(self, n: usize, seed: u64) -> Vec<Vec3> {
        let mut points = self.queries(n, seed);
        points.sort_by_cached_key(|p| morton3(*p));
        points
    }
}

/// The Z-order index of a point of [-1, 1]³, 10 bits per axis.
fn morton3(p: Vec3) -> u32 {
    let quantise = |x: f32| (((x.clamp(-1.0, 1.0) + 1.0) * 511.5) as u32).min(1023);
    // Spreads the 10 bits of `v` to every third bit.
    let spread = |v: u32| {
        let mut v = v & 0x3ff;
        v = (v | (v << 16)) & 0x0300_00ff;
        v = (v | (v << 8)) & 0x0300_f00f;
        v = (v | (v << 4)) & 0x030c_30c3;
        (v | (v << 2)) & 0x0924_9249
    };
    spread(quantise(p.x)) | (spread(quantise(p.y)) << 1) | (spread(quantise(p.z)) << 2)
}
