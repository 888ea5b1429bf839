//! A homogeneous medium (Mitsuba's `homogeneous`): the same extinction σt and albedo
//! `σs/σt` everywhere. RGB coefficients act per channel, as in Mitsuba's RGB variants: the
//! transmittance over `d` is `exp(−σt·d)` in each channel, and free-flight sampling picks a
//! channel uniformly, draws the distance from its exponential, and weighs the outcome by the
//! average of the three channels' densities (the balance heuristic over channels, so a
//! chromatic medium is no noisier than its densest channel requires).
//!
#![doc = include_str!("homogeneous.md")]

use super::phase::PhaseFunction;
use super::sample::FreeFlight;
use crate::color::Rgb;

/// The parameter table of `homogeneous` ([`crate::plugin::medium`]).
///
#[doc = include_str!("homogeneous.md")]
pub const PARAMETERS: &str = include_str!("homogeneous.md");

/// Constant coefficients everywhere.
#[derive(Clone, Debug, PartialEq)]
pub struct Homogeneous {
    /// Extinction per scene unit (the `scale` applied), per channel.
    pub sigma_t: Rgb,
    /// Single-scattering albedo `σs/σt`, per channel, in [0, 1].
    pub albedo: Rgb,
    /// How it scatters.
    pub phase: PhaseFunction,
    /// Whether scatterings in it sample the lights (Mitsuba's `sample_emitters`).
    pub sample_emitters: bool,
}

impl Homogeneous {
    /// A medium of extinction `sigma_t` and albedo `albedo` with phase function `phase`,
    /// sampling the lights.
    pub fn new(sigma_t: Rgb, albedo: Rgb, phase: PhaseFunction) -> Self {
        Self {
            sigma_t,
            albedo,
            phase,
            sample_emitters: true,
        }
    }

    /// The scattering coefficient σs, per channel.
    #[inline]
    pub fn sigma_s(&self) -> Rgb {
        self.sigma_t * self.albedo
    }

    /// `exp(−σt·d)` per channel; 1 where σt is 0, whatever the distance (also infinite).
    #[inline]
    pub fn transmittance(&self, distance: f32) -> Rgb {
        let channel = |s: f32| if s > 0.0 { (-s * distance).exp() } else { 1.0 };
        Rgb::new(
            channel(self.sigma_t.x),
            channel(self.sigma_t.y),
            channel(self.sigma_t.z),
        )
    }

    /// Free-flight sampling over a segment of length `t_max` ([`super::Medium::sample_distance`]).
    #[inline]
    pub fn sample_distance(&self, t_max: f32, u_channel: f32, u: f32) -> FreeFlight {
        let sigma = self.sigma_t.to_array();
        let channel = ((u_channel * 3.0) as usize).min(2);
        let t = if sigma[channel] > 0.0 {
            -(1.0 - u).max(f32::MIN_POSITIVE).ln() / sigma[channel]
        } else {
            f32::INFINITY
        };
        if t < t_max {
            let tr = self.transmittance(t);
            let pdf = (self.sigma_t * tr).element_sum() / 3.0;
            FreeFlight {
                distance: t,
                scattered: true,
                weight: tr * self.sigma_s() / pdf,
            }
        } else {
            let tr = self.transmittance(t_max);
            let pdf = tr.element_sum() / 3.0;
            FreeFlight {
                distance: t_max,
                scattered: false,
                weight: if pdf > 0.0 { tr / pdf } else { Rgb::ZERO },
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use crate::sampling::chi2::{SIGNIFICANCE, expected_1d, p_value};

    fn fog(sigma_t: Rgb) -> Homogeneous {
        Homogeneous::new(sigma_t, Rgb::splat(0.8), PhaseFunction::Isotropic)
    }

    /// The transmittance is Beer–Lambert's, channel by channel.
    #[test]
    fn transmittance_is_beer_lambert() {
        let m = fog(Rgb::new(0.5, 2.0, 0.0));
        let t = m.transmittance(1.5);
        assert!((t.x - (-0.75f32).exp()).abs() < 1e-6);
        assert!((t.y - (-3.0f32).exp()).abs() < 1e-6);
        assert_eq!(t.z, 1.0);
        assert_eq!(m.transmittance(f32::INFINITY), Rgb::new(0.0, 0.0, 1.0));
    }

    /// The sampled distances of a grey medium follow `σ exp(−σ t)` (chi-square on the
    /// distance's cumulative `1 − exp(−σ t)`, which is uniform), and passing through happens
    /// with probability `exp(−σ t_max)`.
    #[test]
    fn free_flight_distances_follow_the_exponential() {
        let sigma = 1.7f32;
        let t_max = 1.2f32;
        let m = fog(Rgb::splat(sigma));
        let mut rng = Rng::for_item(3, 5, 0);
        let n = 200_000;
        let bins = 40;
        let mut counts = vec![0.0f64; bins];
        let mut passed = 0usize;
        let cdf_max = 1.0 - f64::from((-sigma * t_max).exp());
        for _ in 0..n {
            let f = m.sample_distance(t_max, rng.next_f32(), rng.next_f32());
            if f.scattered {
                let c = 1.0 - f64::from((-sigma * f.distance).exp());
                counts[((c / cdf_max * bins as f64) as usize).min(bins - 1)] += 1.0;
            } else {
                assert_eq!(f.distance, t_max);
                passed += 1;
            }
        }
        let scattered = (n - passed) as f64;
        let expected = expected_1d(bins, scattered, |_| 1.0);
        let p = p_value(&counts, &expected).unwrap();
        assert!(p > SIGNIFICANCE, "p = {p}");
        let pass_rate = passed as f64 / n as f64;
        let analytic = f64::from((-sigma * t_max).exp());
        let sd = (analytic * (1.0 - analytic) / n as f64).sqrt();
        assert!(
            (pass_rate - analytic).abs() < 4.0 * sd,
            "{pass_rate} vs {analytic}"
        );
    }

    /// The weights make free-flight sampling unbiased for a chromatic medium: the mean
    /// weight of passing through is the transmittance, and the mean weight of scattering is
    /// `∫ σs exp(−σt t) dt = albedo (1 − exp(−σt t_max))`, in every channel.
    #[test]
    fn free_flight_weights_are_unbiased_per_channel() {
        let m = Homogeneous::new(
            Rgb::new(0.3, 1.0, 4.0),
            Rgb::new(0.9, 0.5, 0.7),
            PhaseFunction::Isotropic,
        );
        let t_max = 0.8;
        let mut rng = Rng::for_item(3, 5, 1);
        let n = 400_000;
        let (mut through, mut scatter) = (Rgb::ZERO, Rgb::ZERO);
        for _ in 0..n {
            let f = m.sample_distance(t_max, rng.next_f32(), rng.next_f32());
            assert!(f.weight.is_finite());
            if f.scattered {
                scatter += f.weight;
            } else {
                through += f.weight;
            }
        }
        let through = through / n as f32;
        let scatter = scatter / n as f32;
        let tr = m.transmittance(t_max);
        let expected_scatter = m.albedo * (Rgb::ONE - tr);
        for c in 0..3 {
            assert!(
                (through[c] - tr[c]).abs() < 0.01 * tr[c].max(0.05),
                "channel {c}: {through} vs {tr}"
            );
            assert!(
                (scatter[c] - expected_scatter[c]).abs() < 0.01 * expected_scatter[c],
                "channel {c}: {scatter} vs {expected_scatter}"
            );
        }
    }
}
