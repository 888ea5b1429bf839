//! Random numbers, sample patterns and sampling distributions.
//!
//! [`Distribution1D`] and [`Distribution2D`] draw from piecewise-constant densities (choosing
//! a light by power, importance-sampling an environment map by luminance × sin θ).
//!
//! Every random decision is drawn from a generator seeded by *what* is being computed (the
//! photon's index, the pixel's coordinates) and the user's seed, never by which thread does it,
//! so images are bit-identical whatever the thread count.

use crate::geometry::Vec3;
use std::f32::consts::PI;

#[cfg(test)]
pub(crate) mod chi2;
mod distribution;

pub use distribution::{Distribution1D, Distribution2D, DistributionError};

/// SplitMix64's finaliser: a strong 64-bit mix, used to derive independent seeds.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A small, fast generator (PCG32, O'Neill 2014) with one stream per seed.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    inc: u64,
}

impl Rng {
    /// A generator for the work item `index` under the user's `seed` in the domain `domain`
    /// (photons, pixels...), so unrelated uses never share a stream.
    pub fn for_item(seed: u64, domain: u64, index: u64) -> Self {
        let a = mix64(seed ^ mix64(domain.wrapping_add(0x9e37_79b9_7f4a_7c15)));
        let b = mix64(a ^ index.wrapping_mul(0xd1b5_4a32_d192_ed03));
        let mut rng = Self {
            state: 0,
            inc: (mix64(b ^ 0x5851_f42d_4c95_7f2d) << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(b);
        rng.next_u32();
        rng
    }

    /// The next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }
}

/// The base-2 radical inverse of `i` (van der Corput), in [0, 1).
#[inline]
pub fn radical_inverse_2(i: u32) -> f32 {
    (i.reverse_bits() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Point `i` of an `n`-point Hammersley set shifted by `offset` (Cranley–Patterson rotation):
/// every elementary interval of area 1/n holds one point, so any `n` is stratified in 2D.
#[inline]
pub fn hammersley(i: u32, n: u32, offset: (f32, f32)) -> (f32, f32) {
    let u = (i as f32 + 0.5) / n as f32 + offset.0;
    let v = radical_inverse_2(i) + offset.1;
    (u - u.floor(), v - v.floor())
}

/// Maps the unit square onto the unit sphere preserving area (uniform directions).
#[inline]
pub fn uniform_sphere(u: f32, v: f32) -> Vec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Maps the unit square onto directions in the cone of half-angle `acos(cos_max)` around +z,
/// uniformly in solid angle.
#[inline]
pub fn uniform_cone(u: f32, v: f32, cos_max: f32) -> Vec3 {
    let z = 1.0 - u * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * v;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Maps the unit square onto the unit disc uniformly by area (polar: `r = √u`, `φ = 2πv`).
#[inline]
pub fn uniform_disk(u: f32, v: f32) -> (f32, f32) {
    let r = u.sqrt();
    let (sin, cos) = (2.0 * PI * v).sin_cos();
    (r * cos, r * sin)
}

/// Cosine-weighted directions on the hemisphere around +z (Malley's method).
#[inline]
pub fn cosine_hemisphere(u: f32, v: f32) -> Vec3 {
    let r = u.sqrt();
    let phi = 2.0 * PI * v;
    let z = (1.0 - u).max(0.0).sqrt();
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_uniform_and_streams_differ() {
        let mut a = Rng::for_item(1, 0, 0);
        let mut b = Rng::for_item(1, 0, 1);
        let n = 100_000;
        let mut mean = 0.0f64;
        let mut same = 0;
        for _ in 0..n {
            let x = a.next_f32();
            assert!((0.0..1.0).contains(&x));
            mean += x as f64;
            if a.next_u32() == b.next_u32() {
                same += 1;
            }
        }
        mean /= n as f64;
        assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
        assert!(same < 5);
    }

    #[test]
    fn hammersley_is_stratified_in_both_axes() {
        let n = 64;
        let mut rows = vec![0; 8];
        let mut cols = vec![0; 8];
        for i in 0..n {
            let (u, v) = hammersley(i, n, (0.3, 0.7));
            rows[(u * 8.0) as usize] += 1;
            cols[(v * 8.0) as usize] += 1;
        }
        assert!(rows.iter().all(|&c| c == 8), "{rows:?}");
        assert!(cols.iter().all(|&c| c == 8), "{cols:?}");
    }

    #[test]
    fn sphere_mapping_is_unit_and_balanced() {
        let n = 4096;
        let mut sum = Vec3::ZERO;
        for i in 0..n {
            let (u, v) = hammersley(i, n, (0.0, 0.0));
            let d = uniform_sphere(u, v);
            assert!((d.length() - 1.0).abs() < 1e-5);
            sum += d;
        }
        assert!((sum / n as f32).length() < 1e-2);
    }

    #[test]
    fn cone_directions_stay_inside_the_cone() {
        let cos_max = 0.9;
        for i in 0..1000 {
            let (u, v) = hammersley(i, 1000, (0.0, 0.0));
            let d = uniform_cone(u, v, cos_max);
            assert!(d.z >= cos_max - 1e-6);
            assert!((d.length() - 1.0).abs() < 1e-5);
        }
    }
}
