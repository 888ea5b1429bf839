//! Phase functions: how a medium scatters, the volume's counterpart of a BSDF. The closed set
//! ([`PhaseFunction`]), each kind in its file. Directions are world directions of travel: the
//! phase function of `(d_in, d_out)` is that of light moving along `d_in` scattered into
//! `d_out`, so `d_out = d_in` is forward scattering. Both are symmetric (reciprocal), so
//! radiance and importance are scattered alike.

use super::henyey_greenstein::HenyeyGreenstein;
use super::isotropic;
use super::sample::PhaseSample;
use crate::geometry::Vec3;

/// A phase function (the closed set of kinds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseFunction {
    /// The same in every direction (Mitsuba's `isotropic`).
    Isotropic,
    /// Henyey–Greenstein with asymmetry `g` (Mitsuba's `hg`).
    HenyeyGreenstein(HenyeyGreenstein),
}

impl PhaseFunction {
    /// The phase function's value for light travelling along `d_in` scattered into `d_out`
    /// (per steradian; it integrates to 1 over `d_out`).
    #[inline]
    pub fn eval(&self, d_in: Vec3, d_out: Vec3) -> f32 {
        match self {
            PhaseFunction::Isotropic => isotropic::VALUE,
            PhaseFunction::HenyeyGreenstein(hg) => hg.eval(d_in.dot(d_out)),
        }
    }

    /// The density with which [`Self::sample`] picks `d_out`: the value itself.
    #[inline]
    pub fn pdf(&self, d_in: Vec3, d_out: Vec3) -> f32 {
        self.eval(d_in, d_out)
    }

    /// A direction drawn in proportion to the phase function, from two uniform numbers.
    #[inline]
    pub fn sample(&self, d_in: Vec3, u: (f32, f32)) -> PhaseSample {
        match self {
            PhaseFunction::Isotropic => isotropic::sample(u),
            PhaseFunction::HenyeyGreenstein(hg) => hg.sample(d_in, u),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testing::chi_square_of;
    use crate::sampling::Rng;
    use crate::sampling::chi2::SIGNIFICANCE;

    fn phases() -> Vec<PhaseFunction> {
        let mut all = vec![PhaseFunction::Isotropic];
        for g in [-0.7, -0.2, 0.0, 0.3, 0.8, 0.95] {
            all.push(PhaseFunction::HenyeyGreenstein(HenyeyGreenstein::new(g)));
        }
        all
    }

    /// Every phase function draws its directions from the density it reports (chi-square,
    /// with the BSDFs' harness), for light arriving along several directions.
    #[test]
    fn sampling_follows_the_density() {
        for (k, phase) in phases().into_iter().enumerate() {
            for d_in in [
                Vec3::Z,
                Vec3::new(0.6, -0.0, 0.8),
                Vec3::new(-0.3, 0.9, -0.3).normalize(),
            ] {
                let mut rng = Rng::for_item(7, 31, k as u64);
                let sample = || {
                    let s = phase.sample(d_in, (rng.next_f32(), rng.next_f32()));
                    assert!((s.d_out.length() - 1.0).abs() < 1e-4);
                    let expected = phase.pdf(d_in, s.d_out);
                    assert!(
                        (s.pdf - expected).abs() <= 2e-3 * expected,
                        "{phase:?}: {} vs {expected}",
                        s.pdf
                    );
                    Some(s.d_out)
                };
                let result = chi_square_of(&|d| phase.pdf(d_in, d), sample, 200_000);
                assert!(
                    result.p_value > SIGNIFICANCE,
                    "{phase:?} from {d_in:?}: {result:?}"
                );
            }
        }
    }

    /// The chi-square test rejects a Henyey–Greenstein sampler of the wrong asymmetry (the
    /// test can fail).
    #[test]
    fn the_test_catches_a_wrong_asymmetry() {
        let wrong = PhaseFunction::HenyeyGreenstein(HenyeyGreenstein::new(0.35));
        let claimed = PhaseFunction::HenyeyGreenstein(HenyeyGreenstein::new(0.3));
        let mut rng = Rng::for_item(7, 31, 99);
        let sample = || {
            Some(
                wrong
                    .sample(Vec3::Z, (rng.next_f32(), rng.next_f32()))
                    .d_out,
            )
        };
        let result = chi_square_of(&|d| claimed.pdf(Vec3::Z, d), sample, 200_000);
        assert!(result.p_value < SIGNIFICANCE, "{result:?}");
    }

    /// Each phase function integrates to 1 over the sphere and is reciprocal.
    #[test]
    fn densities_are_normalised_and_symmetric() {
        for phase in phases() {
            let d_in = Vec3::new(0.2, 0.3, 0.9).normalize();
            let (n_t, n_p) = (400, 200);
            let mut sum = 0.0f64;
            for i in 0..n_t {
                let ct = -1.0 + 2.0 * (i as f64 + 0.5) / n_t as f64;
                let st = (1.0 - ct * ct).sqrt();
                for j in 0..n_p {
                    let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n_p as f64;
                    let d = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                    sum += f64::from(phase.eval(d_in, d));
                    let there = phase.eval(d_in, d);
                    let back = phase.eval(-d, -d_in);
                    assert!((there - back).abs() <= 1e-4 * there.max(1e-3), "{phase:?}");
                }
            }
            let integral = sum * 4.0 * std::f64::consts::PI / (n_t * n_p) as f64;
            assert!((integral - 1.0).abs() < 2e-3, "{phase:?}: {integral}");
        }
    }
}
