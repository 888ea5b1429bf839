//! A heterogeneous medium (Mitsuba's `heterogeneous`): extinction and albedo that vary in
//! space ([`Volume`]s, grids from Mitsuba's `.vol` files). Free-flight distances are sampled by
//! delta tracking against a majorant — the largest extinction of any channel anywhere — and
//! transmittance is estimated by ratio tracking (Novák et al. 2014): tentative collisions at
//! the majorant's rate, each real with probability `mean(σt)/σ̄` and null otherwise, weighted
//! per channel so that chromatic media stay unbiased (Kutz et al. 2017's weighted tracking).
//! Outside the extinction grid's box the medium is empty.
//!
#![doc = include_str!("heterogeneous.md")]

use super::phase::PhaseFunction;
use super::sample::FreeFlight;
use super::volume::Volume;
use crate::color::Rgb;
use crate::geometry::Ray;
use crate::sampling::Rng;

/// The parameter table of `heterogeneous` ([`crate::plugin::medium`]).
///
#[doc = include_str!("heterogeneous.md")]
pub const PARAMETERS: &str = include_str!("heterogeneous.md");

/// The most tentative collisions a tracking walk takes along one segment: a guard against a
/// majorant far above the medium's extinction (each costs a lookup).
const MAX_STEPS: u32 = 100_000;

/// Coefficients that vary in space.
#[derive(Clone, Debug, PartialEq)]
pub struct Heterogeneous {
    /// Extinction per scene unit, before `scale`.
    pub sigma_t: Volume,
    /// Single-scattering albedo.
    pub albedo: Volume,
    /// Factor on the extinction.
    pub scale: f32,
    /// How it scatters.
    pub phase: PhaseFunction,
    /// Whether scatterings in it sample the lights.
    pub sample_emitters: bool,
    /// The majorant σ̄: the largest scaled extinction of any channel anywhere.
    majorant: f32,
}

impl Heterogeneous {
    /// The medium of extinction `sigma_t · scale` and albedo `albedo`.
    pub fn new(sigma_t: Volume, albedo: Volume, scale: f32, phase: PhaseFunction) -> Self {
        let majorant = sigma_t.max().max_element() * scale;
        Self {
            sigma_t,
            albedo,
            scale,
            phase,
            sample_emitters: true,
            majorant,
        }
    }

    /// The majorant σ̄.
    pub fn majorant(&self) -> f32 {
        self.majorant
    }

    /// The part `[t0, t1]` of `[0, t_max]` along `ray` where the medium may be non-empty.
    fn interval(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        let (mut t0, mut t1) = (0.0f32, t_max);
        if let Some(b) = self.sigma_t.bounds() {
            for a in 0..3 {
                let inv = 1.0 / ray.dir[a];
                let (mut near, mut far) = (
                    (b.min[a] - ray.origin[a]) * inv,
                    (b.max[a] - ray.origin[a]) * inv,
                );
                if near > far {
                    std::mem::swap(&mut near, &mut far);
                }
                if near.is_nan() || far.is_nan() {
                    // The ray runs in the slab's plane: inside it or not.
                    if ray.origin[a] < b.min[a] || ray.origin[a] > b.max[a] {
                        return None;
                    }
                    continue;
                }
                t0 = t0.max(near);
                t1 = t1.min(far);
            }
        }
        (t0 < t1 && self.majorant > 0.0).then_some((t0, t1))
    }

    /// The extinction at `p`.
    pub fn sigma_t_at(&self, p: crate::geometry::Vec3) -> Rgb {
        self.sigma_t.eval(p) * self.scale
    }

    /// The scattering coefficient at `p`: `σt · albedo`, as delta tracking weighs a real
    /// collision there.
    pub fn sigma_s_at(&self, p: crate::geometry::Vec3) -> Rgb {
        self.sigma_t_at(p) * self.albedo.eval(p)
    }

    /// The next tentative collision after `t` along a ray, at the majorant's exponential
    /// free-flight distance: delta and ratio tracking step alike.
    #[inline]
    fn next_tentative(&self, t: f32, rng: &mut Rng) -> f32 {
        t - (1.0 - rng.next_f32()).max(f32::MIN_POSITIVE).ln() / self.majorant
    }

    /// Delta tracking over `[0, t_max]` ([`super::Medium::sample_distance`]).
    pub fn sample_distance(&self, ray: &Ray, t_max: f32, rng: &mut Rng) -> FreeFlight {
        let pass = |weight: Rgb| FreeFlight {
            distance: t_max,
            scattered: false,
            weight,
        };
        let Some((t0, t1)) = self.interval(ray, t_max) else {
            return pass(Rgb::ONE);
        };
        let majorant = self.majorant;
        let mut weight = Rgb::ONE;
        let mut t = t0;
        for _ in 0..MAX_STEPS {
            t = self.next_tentative(t, rng);
            if t >= t1 {
                return pass(weight);
            }
            let p = ray.at(t);
            let sigma_t = self.sigma_t_at(p);
            let mean = sigma_t.element_sum() / 3.0;
            let real = (mean / majorant).min(1.0);
            if rng.next_f32() < real {
                let sigma_s = sigma_t * self.albedo.eval(p);
                return FreeFlight {
                    distance: t,
                    scattered: true,
                    weight: weight * sigma_s / mean,
                };
            }
            weight *= (Rgb::splat(majorant) - sigma_t) / (majorant - mean);
        }
        pass(Rgb::ZERO)
    }

    /// Ratio tracking over `[0, distance]` ([`super::Medium::transmittance`]).
    pub fn transmittance(&self, ray: &Ray, distance: f32, rng: &mut Rng) -> Rgb {
        let Some((t0, t1)) = self.interval(ray, distance) else {
            return Rgb::ONE;
        };
        let mut tr = Rgb::ONE;
        let mut t = t0;
        for _ in 0..MAX_STEPS {
            t = self.next_tentative(t, rng);
            if t >= t1 {
                return tr;
            }
            let sigma_t = self.sigma_t.eval(ray.at(t)) * self.scale;
            tr *= Rgb::ONE - sigma_t / self.majorant;
            if tr.max_element() <= 0.0 {
                return Rgb::ZERO;
            }
        }
        Rgb::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Vec3};
    use crate::medium::grid::{GridVolume, read_vol, write_vol};
    use crate::medium::homogeneous::Homogeneous;
    use std::sync::Arc;

    /// A unit-cube grid of constant extinction `sigma` per channel (so the analytic
    /// homogeneous answer holds inside it).
    fn constant_grid(sigma: [f32; 3]) -> Volume {
        let data: Vec<f32> = (0..8).flat_map(|_| sigma).collect();
        let bounds = Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        };
        let file = read_vol(&write_vol([2, 2, 2], 3, bounds, &data)).unwrap();
        Volume::Grid(Arc::new(
            GridVolume::new(file, glam::Affine3A::IDENTITY, false).unwrap(),
        ))
    }

    /// Ratio tracking's mean transmittance through a constant grid (with a majorant above it,
    /// through a second, denser channel) is Beer–Lambert's.
    #[test]
    fn ratio_tracking_agrees_with_the_analytic_transmittance() {
        let sigma = [0.8, 2.0, 3.5];
        let m = Heterogeneous::new(
            constant_grid(sigma),
            Volume::Constant(Rgb::splat(0.5)),
            1.0,
            PhaseFunction::Isotropic,
        );
        // Across the cube at x = 0.5 from outside: 1 unit of medium.
        let ray = Ray::new(Vec3::new(-1.0, 0.5, 0.5), Vec3::X);
        let mut rng = Rng::for_item(4, 4, 4);
        let n = 100_000;
        let mut sum = Rgb::ZERO;
        for _ in 0..n {
            sum += m.transmittance(&ray, 3.0, &mut rng);
        }
        let mean = sum / n as f32;
        for c in 0..3 {
            let expected = (-sigma[c]).exp();
            assert!(
                (mean[c] - expected).abs() < 0.01 * expected.max(0.1),
                "channel {c}: {mean}"
            );
        }
    }

    /// Delta tracking's weights agree with the homogeneous medium's closed forms: passing
    /// through has mean weight `T`, scattering `albedo (1 − T)`, per channel.
    #[test]
    fn delta_tracking_agrees_with_the_homogeneous_medium() {
        let sigma = [0.8, 2.0, 3.5];
        let albedo = Rgb::new(0.9, 0.6, 0.3);
        let m = Heterogeneous::new(
            constant_grid(sigma),
            Volume::Constant(albedo),
            1.0,
            PhaseFunction::Isotropic,
        );
        let analytic = Homogeneous::new(Rgb::from_array(sigma), albedo, PhaseFunction::Isotropic);
        let ray = Ray::new(Vec3::new(0.0, 0.5, 0.5), Vec3::X);
        let t_max = 0.7;
        let mut rng = Rng::for_item(4, 4, 5);
        let n = 200_000;
        let (mut through, mut scatter) = (Rgb::ZERO, Rgb::ZERO);
        let mut distances = 0.0f64;
        let mut scatters = 0usize;
        for _ in 0..n {
            let f = m.sample_distance(&ray, t_max, &mut rng);
            if f.scattered {
                scatter += f.weight;
                distances += f64::from(f.distance);
                scatters += 1;
            } else {
                through += f.weight;
            }
        }
        let tr = analytic.transmittance(t_max);
        let expected_scatter = albedo * (Rgb::ONE - tr);
        for c in 0..3 {
            let t = through[c] / n as f32;
            let s = scatter[c] / n as f32;
            assert!(
                (t - tr[c]).abs() < 0.015 * tr[c].max(0.1),
                "channel {c}: {t} vs {}",
                tr[c]
            );
            assert!(
                (s - expected_scatter[c]).abs() < 0.015 * expected_scatter[c],
                "channel {c}: {s} vs {}",
                expected_scatter[c]
            );
        }
        assert!(scatters > 0 && distances / (scatters as f64) < f64::from(t_max));
    }

    /// Outside the grid's box the medium is empty: a ray that misses it passes with weight 1.
    #[test]
    fn outside_the_grid_nothing_happens() {
        let m = Heterogeneous::new(
            constant_grid([5.0; 3]),
            Volume::Constant(Rgb::ONE),
            1.0,
            PhaseFunction::Isotropic,
        );
        let ray = Ray::new(Vec3::new(-1.0, 2.0, 0.5), Vec3::X);
        let mut rng = Rng::for_item(4, 4, 6);
        let f = m.sample_distance(&ray, 10.0, &mut rng);
        assert!(!f.scattered && f.weight == Rgb::ONE);
        assert_eq!(m.transmittance(&ray, 10.0, &mut rng), Rgb::ONE);
    }
}
