//! The Russian roulette of the seed's classic model at a transparent surface, shared by the
//! RGB photon pass ([`super::trace::trace_one`]) and the spectral one
//! ([`super::spectral::trace_one_spectral`]).

use crate::material::ClassicMaterial;

/// What becomes of a photon at a transparent surface of the seed's classic model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ClassicFate {
    /// Along the mirror direction.
    Reflected,
    /// Through the surface (or, past the critical angle, reflected after all).
    Refracted,
    /// Left there: the photon ends.
    Absorbed,
}

/// The Russian roulette, on `xi` uniform in [0, 1), over a transparent classic surface's
/// `reflectivity` and `transparency` (scaled together to sum to 1 where they sum past it; the
/// rest of 1 is absorbed). The photon keeps its power whatever it does: the expected power
/// each way is the surface's fraction.
pub(super) fn classic_fate(m: &ClassicMaterial, xi: f32) -> ClassicFate {
    let sum = m.reflectivity + m.transparency;
    let scale = if sum > 1.0 { 1.0 / sum } else { 1.0 };
    if xi < m.reflectivity * scale {
        ClassicFate::Reflected
    } else if xi < sum * scale {
        ClassicFate::Refracted
    } else {
        ClassicFate::Absorbed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The share of each fate over `n` evenly spaced `xi`.
    fn shares(reflectivity: f32, transparency: f32, n: usize) -> [f64; 3] {
        let m = ClassicMaterial {
            dispersion: None,
            reflectivity,
            transparency,
            ..ClassicMaterial::default()
        };
        let mut counts = [0usize; 3];
        for i in 0..n {
            let xi = (i as f32 + 0.5) / n as f32;
            counts[classic_fate(&m, xi) as usize] += 1;
        }
        counts.map(|c| c as f64 / n as f64)
    }

    #[test]
    fn each_fate_has_the_surfaces_share_scaled_to_at_most_one() {
        let n = 10_000;
        for ((r, t), want) in [
            ((0.3f32, 0.5f32), [0.3, 0.5, 0.2]),
            ((0.8, 0.6), [0.8 / 1.4, 0.6 / 1.4, 0.0]),
            ((0.0, 1.0), [0.0, 1.0, 0.0]),
        ] {
            let got = shares(r, t, n);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() <= 2.0 / n as f64,
                    "reflectivity {r}, transparency {t}: {got:?} against {want:?}"
                );
            }
        }
    }
}
