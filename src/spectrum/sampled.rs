//! Hero-wavelength sampling (Wilkie, Nawaz, Droske, Weidlich, Hanika 2014, "Hero Wavelength
//! Spectral Sampling"): a camera path or a photon carries [`WAVELENGTHS`] wavelengths: a uniform
//! number `u` for the hero and `u + j/4` (wrapping round) for the others, so that the four
//! stratify the unit interval, each mapped to 360–830 nm by the density of the eye's response
//! ([`visible_pdf`], pbrt-v4's `SampleVisibleWavelengths`: `p(λ) ∝ 1 / cosh²(0.0072 (λ − 538))`),
//! which puts the wavelengths where the CIE observer sees them and leaves far less colour noise
//! than a uniform density would (at one sample a pixel a white wall was a field of coloured
//! speckles). Values along the path are a [`Sampled`] per wavelength. The four share every
//! direction the path takes, and each is an unbiased estimate `f(λⱼ) / p(λⱼ)` on its own (each
//! is distributed by `p`), so their mean is too.
//!
//! Where a delta lobe sends the wavelengths different ways (refraction through a dispersive
//! interface), only the hero can follow: [`Wavelengths::keep_hero_only`] zeroes the others and
//! multiplies the hero's value by four. Why four: the pixel estimate is the mean over the four
//! wavelengths of `f(λⱼ) / p(λⱼ)`; after the split the path exists for the hero only, and the
//! hero alone is an unbiased estimate `f(λ_h) / p(λ_h)` (it is drawn by `p`), so its term must carry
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

/// The density, per nm, of the wavelengths [`Wavelengths::sample`] draws:
/// `0.0039398042 / cosh²(0.0072 (λ − 538))` over 360–830 nm (pbrt-v4's
/// `VisibleWavelengthsPDF`, a fit to the eye's luminous response normalised over the range),
/// zero outside.
#[inline]
pub fn visible_pdf(lambda: f32) -> f32 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let c = (0.0072 * (lambda - 538.0)).cosh();
    0.003_939_804 / (c * c)
}

/// The wavelength at which the cumulative distribution of [`visible_pdf`] reaches `u`
/// (pbrt-v4's `SampleVisibleWavelengths`).
#[inline]
pub fn sample_visible(u: f32) -> f32 {
    (538.0 - 138.888_89 * (0.856_910_6 - 1.827_502 * u).atanh()).clamp(LAMBDA_MIN, LAMBDA_MAX)
}

/// The inverse of [`sample_visible`]: the `u` at which it gives `lambda`.
#[inline]
pub fn visible_cdf(lambda: f32) -> f32 {
    ((0.856_910_6 + (0.0072 * (lambda - 538.0)).tanh()) / 1.827_502).clamp(0.0, 1.0)
}

/// The wavelengths a path carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wavelengths {
    /// In nm; the first is the hero.
    pub lambda: [f32; WAVELENGTHS],
    /// The density each was drawn with ([`visible_pdf`]), per nm.
    pub pdf: [f32; WAVELENGTHS],
    /// Whether the secondaries were dropped ([`Self::keep_hero_only`]).
    pub hero_only: bool,
}

impl Wavelengths {
    /// The wavelengths for a uniform number `u` in [0, 1): `u` for the hero, the others a
    /// quarter further each (wrapping round), each mapped by [`sample_visible`].
    pub fn sample(u: f32) -> Self {
        let mut lambda = [0.0; WAVELENGTHS];
        for (j, l) in lambda.iter_mut().enumerate() {
            *l = sample_visible((u + j as f32 / WAVELENGTHS as f32).fract());
        }
        Self {
            lambda,
            pdf: lambda.map(visible_pdf),
            hero_only: false,
        }
    }

    /// The wavelengths whose hero is `lambda` (what [`Self::sample`] gives for the `u` that
    /// maps to it), for tests at chosen wavelengths.
    pub fn with_hero(lambda: f32) -> Self {
        let mut w = Self::sample(visible_cdf(lambda));
        w.lambda[0] = lambda;
        w.pdf[0] = visible_pdf(lambda);
        w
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
        let (mut lambda, mut pdf) = (self.lambda, self.pdf);
        lambda.rotate_left(j);
        pdf.rotate_left(j);
        Self {
            lambda,
            pdf,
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

/// The linear sRGB of a spectral sample: `mean_j value_j · x̄ȳz̄(λⱼ) / p(λⱼ)` with the density
/// each wavelength was drawn with, scaled like the CIE conversion of spectra
/// ([`super::list_to_srgb`]), then Mitsuba's XYZ → sRGB.
pub fn to_rgb(value: Sampled, wavelengths: &Wavelengths) -> Rgb {
    let mut xyz = [0.0f64; 3];
    let v = value.to_array();
    for (j, &l) in wavelengths.lambda.iter().enumerate() {
        if v[j] == 0.0 {
            continue;
        }
        let pdf = f64::from(wavelengths.pdf[j]);
        if pdf <= 0.0 {
            continue;
        }
        let bar = super::xyz_bar(f64::from(l));
        for c in 0..3 {
            xyz[c] += bar[c] * f64::from(v[j]) / pdf;
        }
    }
    let scale = super::cie::Y_NORMALIZATION / WAVELENGTHS as f64;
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
    fn the_visible_density_integrates_to_one_and_its_sampler_follows_it() {
        // ∫ p = 1 over 360–830 nm (midpoint rule, 0.1 nm steps).
        let integral: f64 = (0..4700)
            .map(|i| f64::from(visible_pdf(360.05 + i as f32 * 0.1)) * 0.1)
            .sum();
        assert!((integral - 1.0).abs() < 2e-3, "{integral}");
        // The sampler inverts the distribution: u → λ → u.
        for i in 0..=100 {
            let u = i as f32 / 100.0;
            let back = visible_cdf(sample_visible(u));
            assert!((back - u).abs() < 2e-3, "{u} -> {back}");
        }
        // Chi-square of 200 000 samples in 20 bins of equal probability
        // under p (bin edges from p's own integral): 19 degrees of freedom, the 0.1 % critical
        // value is 43.8.
        let mut edges = vec![LAMBDA_MIN];
        let mut acc = 0.0f64;
        let mut lambda = LAMBDA_MIN;
        while lambda < LAMBDA_MAX {
            acc += f64::from(visible_pdf(lambda + 0.005)) * 0.01;
            lambda += 0.01;
            if acc >= edges.len() as f64 / 20.0 && edges.len() < 20 {
                edges.push(lambda);
            }
        }
        edges.push(LAMBDA_MAX + 1.0);
        let mut rng = Rng::for_item(5, 0, 0);
        let n = 200_000;
        let mut counts = [0u32; 20];
        for _ in 0..n {
            let l = sample_visible(rng.next_f32());
            let bin = edges.partition_point(|&e| e <= l).clamp(1, 20) - 1;
            counts[bin] += 1;
        }
        let expected = n as f64 / 20.0;
        let chi2: f64 = counts
            .iter()
            .map(|&c| (f64::from(c) - expected).powi(2) / expected)
            .sum();
        assert!(chi2 < 43.8, "chi-square {chi2}: {counts:?}");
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
        // Stratified in the primary sample space: the four cumulative probabilities a quarter
        // apart.
        let mut u = w.lambda.map(visible_cdf);
        u.sort_by(f32::total_cmp);
        for pair in u.windows(2) {
            assert!((pair[1] - pair[0] - 0.25).abs() < 1e-3, "{u:?}");
        }
        assert_eq!(w.pdf, w.lambda.map(visible_pdf));
        let chosen = Wavelengths::with_hero(612.0);
        assert!((chosen.hero() - 612.0).abs() < 1e-6 && chosen.pdf[0] == visible_pdf(612.0));
        // A branch of one wavelength: that wavelength first, the others its rotations.
        let alone = w.only(2);
        assert!(alone.hero_only && !w.hero_only);
        assert_eq!(alone.hero(), w.lambda[2]);
        assert_eq!(alone.lambda[1], w.lambda[3]);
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
