//! Hero-wavelength sampling (Wilkie, Nawaz, Droske, Weidlich, Hanika 2014, "Hero Wavelength
//! Spectral Sampling"): a camera path or a photon carries [`WAVELENGTHS`] wavelengths, a hero
//! drawn uniformly over 360–830 nm and the others the hero rotated by a quarter of the range
//! each (wrapping round), so that together they stratify the range; values along the path are
//! a [`Sampled`] per wavelength. The four share every direction the path takes, and each is an
//! unbiased estimate on its own (each is uniformly distributed), so their mean is too.
//!
//! Where a delta lobe sends the wavelengths different ways (refraction through a dispersive
//! interface), only the hero can follow: [`Wavelengths::keep_hero_only`] zeroes the others and
//! multiplies the hero's value by four. Why four: the pixel estimate is the mean over the four
//! wavelengths of `f(λⱼ) / p(λⱼ)`; after the split the path exists for the hero only, and the
//! hero alone is an unbiased estimate `f(λ_h) / p(λ_h)` (it is uniform), so its term must carry
//! the whole mean, four times its quarter. (Weighting the secondaries by MIS instead, as
//! Wilkie et al. do for lobes with densities, gives them zero weight here: the probability that
//! another wavelength's refraction picks the hero's direction is zero.) pbrt-v4's
//! `TerminateSecondary` does the same. A path that can branch may instead split there, one
//! branch a wavelength ([`Wavelengths::only`]), which is what the Whitted camera pass does.
//!
//! RGB inputs become spectra by [`super::upsample`]: reflectances as smooth spectra
//! ([`reflectance`]), emitted RGB as that spectrum times D65 ([`illuminant`]), as Mitsuba 3's
//! spectral variants do. A sample's values go back to linear sRGB through the CIE 1931 observer
//! ([`to_rgb`]).

use super::upsample::sigmoid_for;
use crate::color::Rgb;

/// Wavelengths a path carries.
pub const WAVELENGTHS: usize = 4;

/// Shortest wavelength sampled, nm.
pub const LAMBDA_MIN: f32 = 360.0;
/// Longest wavelength sampled, nm.
pub const LAMBDA_MAX: f32 = 830.0;

/// A value per wavelength of a [`Wavelengths`].
pub type Sampled = glam::Vec4;

/// The wavelengths a path carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wavelengths {
    /// In nm; the first is the hero.
    pub lambda: [f32; WAVELENGTHS],
    /// Whether the secondaries were dropped ([`Self::keep_hero_only`]).
    pub hero_only: bool,
}

impl Wavelengths {
    /// The wavelengths for a uniform number `u` in [0, 1): the hero at `u` of the range, the
    /// others a quarter of the range apart, wrapping round.
    pub fn sample(u: f32) -> Self {
        let range = LAMBDA_MAX - LAMBDA_MIN;
        let mut lambda = [0.0; WAVELENGTHS];
        for (j, l) in lambda.iter_mut().enumerate() {
            let v = (u + j as f32 / WAVELENGTHS as f32).fract();
            *l = (LAMBDA_MIN + v * range).clamp(LAMBDA_MIN, LAMBDA_MAX);
        }
        Self {
            lambda,
            hero_only: false,
        }
    }

    /// The hero wavelength.
    #[inline]
    pub fn hero(&self) -> f32 {
        self.lambda[0]
    }

    /// Drops the secondary wavelengths at a dispersive delta lobe: their values become zero,
    /// the hero's is multiplied by four (see the module documentation). Once only.
    pub fn keep_hero_only(&mut self, value: &mut Sampled) {
        if !self.hero_only {
            self.hero_only = true;
            *value = Sampled::new(value.x * WAVELENGTHS as f32, 0.0, 0.0, 0.0);
        }
    }

    /// The path of wavelength `j` alone, where a dispersive delta lobe splits a path that can
    /// branch (the Whitted camera pass): that wavelength as the hero, the secondaries marked
    /// dropped. The branch's value counts at its first wavelength only, for wavelength `j` of
    /// the path it left, with no factor: each wavelength then has its own path and its own
    /// estimate, as before the split — splitting instead of dropping, at four times the rays
    /// behind the interface and without the colour noise of one wavelength a sample.
    pub fn only(&self, j: usize) -> Self {
        let mut lambda = self.lambda;
        lambda.rotate_left(j);
        Self {
            lambda,
            hero_only: true,
        }
    }

    /// `f` at each wavelength.
    #[inline]
    pub fn map(&self, f: impl Fn(f32) -> f32) -> Sampled {
        Sampled::from_array(self.lambda.map(f))
    }
}

/// The smooth reflectance spectrum of the RGB colour `c` at the wavelengths:
/// `max(c) · s_{c / max(c)}(λ)`, homogeneous in `c` (see [`super::upsample`]); negative channels
/// count as zero.
pub fn reflectance(c: Rgb, wavelengths: &Wavelengths) -> Sampled {
    let c = c.max(Rgb::ZERO);
    let m = c.max_element();
    if m <= 0.0 || !m.is_finite() {
        return Sampled::ZERO;
    }
    if c.x == c.y && c.y == c.z {
        return Sampled::splat(m);
    }
    let s = sigmoid_for([c.x / m, c.y / m, c.z / m]);
    wavelengths.map(|l| s.at(l)) * m
}

/// The emission spectrum of the RGB radiance `c` at the wavelengths: its reflectance spectrum
/// times D65 (normalised, as Mitsuba's spectral variants take an emitter's RGB), so that
/// [`to_rgb`] gives `c` back.
pub fn illuminant(c: Rgb, wavelengths: &Wavelengths) -> Sampled {
    reflectance(c, wavelengths) * wavelengths.map(|l| super::d65(f64::from(l)) as f32)
}

/// The linear sRGB of a spectral sample: `mean_j value_j · x̄ȳz̄(λⱼ) / p(λⱼ)` with the uniform
/// density `p = 1 / 470 nm`, scaled like the CIE conversion of spectra ([`super::list_to_srgb`]),
/// then Mitsuba's XYZ → sRGB.
pub fn to_rgb(value: Sampled, wavelengths: &Wavelengths) -> Rgb {
    let mut xyz = [0.0f64; 3];
    let v = value.to_array();
    for (j, &l) in wavelengths.lambda.iter().enumerate() {
        if v[j] == 0.0 {
            continue;
        }
        let bar = super::xyz_bar(f64::from(l));
        for c in 0..3 {
            xyz[c] += bar[c] * f64::from(v[j]);
        }
    }
    let scale =
        f64::from(LAMBDA_MAX - LAMBDA_MIN) / WAVELENGTHS as f64 * super::cie::Y_NORMALIZATION;
    let rgb = super::xyz_to_srgb(xyz.map(|c| c * scale));
    Rgb::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    /// The integral (not a sample) of a spectrum given at any wavelength, in linear sRGB.
    fn integrate(f: impl Fn(&Wavelengths) -> Sampled) -> Rgb {
        // Heroes evenly spaced over the range, each with its three rotations.
        let steps = 470;
        let mut sum = Rgb::ZERO;
        for k in 0..steps {
            let w = Wavelengths::sample((k as f32 + 0.5) / steps as f32);
            sum += to_rgb(f(&w), &w);
        }
        sum / steps as f32
    }

    #[test]
    fn rgb_to_spectrum_to_rgb_round_trips_within_one_percent_over_the_gamut() {
        let n = 10;
        let mut worst = (0.0f32, Rgb::ZERO, Rgb::ZERO);
        for r in 0..=n {
            for g in 0..=n {
                for b in 0..=n {
                    let c = Rgb::new(r as f32, g as f32, b as f32) / n as f32;
                    for (back, usage) in [
                        (integrate(|w| illuminant(c, w)), "illuminant"),
                        (
                            integrate(|w| {
                                reflectance(c, w)
                                    * w.map(|l| crate::spectrum::d65(f64::from(l)) as f32)
                            }),
                            "reflectance under D65",
                        ),
                    ] {
                        let err = (back - c).abs().max_element() / c.max_element().max(1e-3);
                        assert!(
                            err < 0.01,
                            "{usage} {c}: back {back}, error {:.2} %",
                            err * 100.0
                        );
                        if err > worst.0 {
                            worst = (err, c, back);
                        }
                    }
                }
            }
        }
        eprintln!(
            "worst round trip {:.3} % at {} -> {}",
            worst.0 * 100.0,
            worst.1,
            worst.2
        );
    }

    #[test]
    fn reflectance_spectra_are_bounded_smooth_and_homogeneous() {
        let mut rng = Rng::for_item(3, 0, 0);
        for _ in 0..200 {
            let c = Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            let w = Wavelengths::sample(rng.next_f32());
            let s = reflectance(c, &w);
            assert!(s.min_element() >= 0.0 && s.max_element() <= c.max_element() + 1e-6);
            let k = 0.37;
            let scaled = reflectance(c * k, &w);
            assert!((scaled - s * k).abs().max_element() < 1e-5);
        }
        let w = Wavelengths::sample(0.3);
        assert_eq!(reflectance(Rgb::splat(0.5), &w), Sampled::splat(0.5));
    }

    #[test]
    fn wavelengths_are_stratified_and_keep_hero_weights_the_hero_by_four() {
        let w = Wavelengths::sample(0.9);
        let mut sorted = w.lambda;
        sorted.sort_by(f32::total_cmp);
        for pair in sorted.windows(2) {
            assert!((pair[1] - pair[0] - 117.5).abs() < 1e-3, "{sorted:?}");
        }
        let mut w = w;
        let mut v = Sampled::new(1.0, 2.0, 3.0, 4.0);
        w.keep_hero_only(&mut v);
        assert_eq!(v, Sampled::new(4.0, 0.0, 0.0, 0.0));
        w.keep_hero_only(&mut v);
        assert_eq!(v, Sampled::new(4.0, 0.0, 0.0, 0.0));
        // The hero alone is an unbiased estimate: over stratified heroes it integrates a white
        // illuminant to the same colour as all four.
        let white = Rgb::ONE;
        let all = integrate(|w| illuminant(white, w));
        let hero = integrate(|w| {
            let mut w = *w;
            let mut v = illuminant(white, &w);
            w.keep_hero_only(&mut v);
            v
        });
        assert!((all - hero).abs().max_element() < 0.01, "{all} {hero}");
    }
}
