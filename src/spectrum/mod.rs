//! Spectra given by wavelength, turned into the linear sRGB (Rec. 709) triples caustic renders
//! with, exactly as Mitsuba 3's RGB variants turn them: the spectrum is linearly interpolated at
//! 1000 wavelengths evenly spread over 360–830 nm (zero outside its own range), weighted by the
//! CIE 1931 matching functions — and, for what is not light (reflectances, indices), by the D65
//! illuminant, so that a flat reflectance of one stays white — summed into XYZ, scaled to unit
//! luminance and mapped to sRGB with Mitsuba's `xyz_to_srgb` matrix; negative channels are
//! clamped to zero, and reflectances to at most one (Mitsuba's `spectrum_list_to_srgb`).
//!
//! | a spectrum given as | converted with | as Mitsuba does for |
//! | --- | --- | --- |
//! | a BSDF's reflectance or transmittance | D65, clamped to [0, 1] | [`SpectrumUse::Reflectance`] |
//! | a conductor's η or k in the scene | D65, ≥ 0 | [`SpectrumUse::Unbounded`] |
//! | an emitter's radiance or intensity | no D65, ≥ 0 | [`SpectrumUse::Emission`] |
//! | a named conductor's η, k tables | no D65, ≥ 0 | [`NamedConductor::rgb`] |
//!
//! A single number is a flat spectrum: Mitsuba keeps it as it is on a BSDF and converts it like
//! a flat spectrum on an emitter, which is then not white but the sRGB of the equal-energy
//! illuminant E, `value · (1.205, 0.948, 0.909)` ([`uniform`]: `X = Y = Z = value` in sRGB).

pub mod cie;
pub mod conductors;
pub mod ior;
pub mod sampled;
pub mod upsample;

use crate::color::Rgb;

/// What a spectrum describes, which decides how Mitsuba converts it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumUse {
    /// A reflectance or transmittance: under D65, clamped to [0, 1].
    Reflectance,
    /// Any other non-emitted quantity (an index of refraction): under D65, only negatives clamped.
    Unbounded,
    /// Emitted light: as it is (no illuminant), only negatives clamped.
    Emission,
}

/// A spectrum as a scene gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Uniform(f64),
    /// (wavelength in nm, value) pairs, wavelengths strictly increasing, at least two.
    Sampled(Vec<(f64, f64)>),
}

impl Spectrum {
    /// Parses Mitsuba's `<spectrum value="...">`: one number, or `wavelength:value` pairs
    /// separated by commas and/or white space. The error says what is wrong, in Mitsuba's
    /// words where it has them.
    pub fn parse(text: &str) -> Result<Self, String> {
        let tokens: Vec<&str> = crate::numbers::list_items(text).collect();
        if tokens.len() == 1 && !tokens[0].contains(':') {
            let v: f64 = tokens[0].parse().map_err(|_| {
                format!("could not parse the uniform spectrum value {:?}", tokens[0])
            })?;
            if !v.is_finite() {
                return Err(format!("the spectrum value {v} is not finite"));
            }
            return Ok(Self::Uniform(v));
        }
        let mut pairs = Vec::with_capacity(tokens.len());
        for t in tokens {
            let Some((w, v)) = t.split_once(':') else {
                return Err(format!(
                    "invalid spectrum value {t:?} (expected wavelength:value pairs)"
                ));
            };
            let w: f64 = w.trim().parse().map_err(|_| {
                format!("invalid wavelength {w:?} in {t:?} (expected a number in nm)")
            })?;
            let v: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("invalid value {v:?} in {t:?}"))?;
            if !w.is_finite() || !v.is_finite() {
                return Err(format!("the spectrum entry {t:?} is not finite"));
            }
            pairs.push((w, v));
        }
        Self::sampled(pairs)
    }

    /// A sampled spectrum, checked: at least two entries, wavelengths strictly increasing.
    pub fn sampled(pairs: Vec<(f64, f64)>) -> Result<Self, String> {
        check_wavelengths(&pairs, "a spectrum must have at least two entries")?;
        Ok(Self::Sampled(pairs))
    }

    /// Parses the text of a Mitsuba `.spd` file: one `wavelength value` pair a line, `#`
    /// comments and blank lines ignored.
    pub fn parse_spd(text: &str) -> Result<Self, String> {
        let mut pairs = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let mut it = line.split_whitespace();
            let (Some(w), Some(v), None) = (it.next(), it.next(), it.next()) else {
                return Err(format!(
                    "line {}: expected a wavelength and a value, found {line:?}",
                    n + 1
                ));
            };
            let parse = |s: &str| {
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("line {}: {s:?} is not a number", n + 1))
            };
            pairs.push((parse(w)?, parse(v)?));
        }
        Self::sampled(pairs)
    }

    /// The RGB triple Mitsuba's RGB variants use for this spectrum in the role `usage`.
    pub fn to_rgb(&self, usage: SpectrumUse) -> Rgb {
        match self {
            Self::Uniform(v) => match usage {
                SpectrumUse::Emission => uniform(*v),
                _ => Rgb::splat(*v as f32),
            },
            Self::Sampled(pairs) => {
                let (bounded, d65) = match usage {
                    SpectrumUse::Reflectance => (true, true),
                    SpectrumUse::Unbounded => (false, true),
                    SpectrumUse::Emission => (false, false),
                };
                let w: Vec<f64> = pairs.iter().map(|p| p.0).collect();
                let v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
                let rgb = list_to_srgb(&w, &v, bounded, d65);
                Rgb::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32)
            }
        }
    }
}

/// A flat emission spectrum of `value` in RGB: the sRGB of the equal-energy illuminant, whose
/// tristimulus values are `X = Y = Z = value` (as Mitsuba converts a uniform emitted spectrum).
pub fn uniform(value: f64) -> Rgb {
    let rgb = xyz_to_srgb([value; 3]);
    Rgb::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32)
}

/// Mitsuba's XYZ → linear sRGB (Rec. 709) matrix.
fn xyz_to_srgb([x, y, z]: [f64; 3]) -> [f64; 3] {
    [
        3.240_479 * x - 1.537_150 * y - 0.498_535 * z,
        -0.969_256 * x + 1.875_991 * y + 0.041_556 * z,
        0.055_648 * x - 0.204_043 * y + 1.057_311 * z,
    ]
}

/// The CIE 1931 matching functions at `lambda` nm, linearly interpolated in the table (zero
/// outside 360–830 nm).
fn xyz_bar(lambda: f64) -> [f64; 3] {
    if !(cie::MIN..=cie::MAX).contains(&lambda) {
        return [0.0; 3];
    }
    let (i0, w1) = table_position(lambda);
    let lerp = |t: &[f32; cie::SAMPLES]| f64::from(t[i0]) * (1.0 - w1) + f64::from(t[i0 + 1]) * w1;
    [lerp(&cie::X_BAR), lerp(&cie::Y_BAR), lerp(&cie::Z_BAR)]
}

/// The normalised D65 illuminant at `lambda` nm.
fn d65(lambda: f64) -> f64 {
    if !(cie::MIN..=cie::MAX).contains(&lambda) {
        return 0.0;
    }
    let (i0, w1) = table_position(lambda);
    f64::from(cie::D65[i0]) * (1.0 - w1) + f64::from(cie::D65[i0 + 1]) * w1
}

/// The table interval of `lambda` and the weight of its upper end.
#[inline]
fn table_position(lambda: f64) -> (usize, f64) {
    let t = (lambda - cie::MIN) * ((cie::SAMPLES - 1) as f64 / (cie::MAX - cie::MIN));
    let i0 = (t.max(0.0) as usize).min(cie::SAMPLES - 2);
    (i0, t - i0 as f64)
}

/// Mitsuba's `spectrum_list_to_srgb`: the spectrum (`wavelengths` increasing) in linear sRGB.
pub fn list_to_srgb(
    wavelengths: &[f64],
    values: &[f64],
    bounded: bool,
    with_d65: bool,
) -> [f64; 3] {
    const STEPS: usize = 1000;
    let (first, last) = (wavelengths[0], wavelengths[wavelengths.len() - 1]);
    let mut xyz = [0.0f64; 3];
    for i in 0..STEPS {
        let w = cie::MIN + (i as f64 / (STEPS - 1) as f64) * (cie::MAX - cie::MIN);
        if w < first || w > last {
            continue;
        }
        // The interval [w0, w1] holding w (the last one for w at the last wavelength).
        let index = wavelengths
            .partition_point(|&x| x <= w)
            .saturating_sub(1)
            .min(wavelengths.len() - 2);
        let (w0, w1) = (wavelengths[index], wavelengths[index + 1]);
        let (v0, v1) = (values[index], values[index + 1]);
        let v = ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1);
        let weight = v * if with_d65 { d65(w) } else { 1.0 };
        let bar = xyz_bar(w);
        for c in 0..3 {
            xyz[c] += bar[c] * weight;
        }
    }
    let scale = (cie::MAX - cie::MIN) / STEPS as f64 * cie::Y_NORMALIZATION;
    xyz_to_srgb(xyz.map(|c| c * scale)).map(|c| {
        if bounded {
            c.clamp(0.0, 1.0)
        } else {
            c.max(0.0)
        }
    })
}

/// One of Mitsuba's named conductors (`material = "Au"`).
#[derive(Clone, Copy, Debug)]
pub struct NamedConductor {
    spectra: &'static conductors::ConductorSpectra,
}

impl NamedConductor {
    /// The conductor of that name (exactly as Mitsuba spells it: `"Au"`, `"Cu_palik"`).
    pub fn find(name: &str) -> Option<Self> {
        conductors::CONDUCTORS
            .iter()
            .find(|c| c.name == name)
            .map(|spectra| Self { spectra })
    }

    /// Every name there is, for error messages.
    pub fn names() -> impl Iterator<Item = &'static str> + Clone {
        conductors::CONDUCTORS.iter().map(|c| c.name)
    }

    /// Its complex index `(η, k)` in RGB, as Mitsuba's RGB variants have it (Mitsuba's
    /// `complex_ior_from_file`: no illuminant, unbounded).
    pub fn rgb(&self) -> (Rgb, Rgb) {
        let convert = |table: &[(f32, f32)]| {
            let w: Vec<f64> = table.iter().map(|p| f64::from(p.0)).collect();
            let v: Vec<f64> = table.iter().map(|p| f64::from(p.1)).collect();
            let c = list_to_srgb(&w, &v, false, false);
            Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32)
        };
        (convert(self.spectra.eta), convert(self.spectra.k))
    }
}

/// The check every table over wavelengths (nm, value) passes: at least two pairs (`too_few`
/// says otherwise), wavelengths strictly increasing.
pub(crate) fn check_wavelengths(pairs: &[(f64, f64)], too_few: &str) -> Result<(), String> {
    if pairs.len() < 2 {
        return Err(too_few.into());
    }
    if let Some(w) = pairs.windows(2).find(|w| w[1].0 <= w[0].0) {
        return Err(format!(
            "wavelengths must be given in increasing order ({} nm, then {} nm)",
            w[0].0, w[1].0
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_spectra_are_white_under_d65_and_e_white_without() {
        let flat = Spectrum::parse("360:1, 830:1").unwrap();
        let near = |got: Rgb, want: Rgb, tolerance: f32| {
            assert!((got - want).abs().max_element() < tolerance, "{got}");
        };
        near(flat.to_rgb(SpectrumUse::Reflectance), Rgb::ONE, 2e-3);
        // The equal-energy white in sRGB, integrated and as Mitsuba takes a uniform emission.
        let e = Spectrum::parse("360:1, 830:1")
            .unwrap()
            .to_rgb(SpectrumUse::Emission);
        near(e, Rgb::new(1.204_88, 0.948_229, 0.909_267), 1e-5);
        near(
            uniform(1.0),
            Rgb::new(1.204_794, 0.948_291, 0.908_916),
            1e-6,
        );
        // A uniform number on a BSDF is kept as it is.
        assert_eq!(
            Spectrum::parse("0.3")
                .unwrap()
                .to_rgb(SpectrumUse::Reflectance),
            Rgb::splat(0.3)
        );
    }

    #[test]
    fn parsing_follows_mitsubas_rules() {
        let a = Spectrum::parse("400:0.5, 500:0.8").unwrap();
        assert_eq!(Spectrum::parse("400:0.5,500:0.8").unwrap(), a);
        assert_eq!(Spectrum::parse(" 400:0.5   500:0.8 ,").unwrap(), a);
        for (text, says) in [
            ("500:0.5", "at least two"),
            ("500:0.5, 400:0.8", "increasing"),
            ("400:0.5, 400:0.8", "increasing"),
            ("0.5, 0.6", "wavelength:value"),
            ("abc", "abc"),
        ] {
            let e = Spectrum::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
        assert!(Spectrum::parse("400:x, 500:1").is_err());
        let spd = Spectrum::parse_spd("# comment\n400 0.5\n\n500 0.8 # tail\n").unwrap();
        assert_eq!(spd, a);
        assert!(
            Spectrum::parse_spd("400 0.5 1\n500 1")
                .unwrap_err()
                .contains("line 1")
        );
    }

    #[test]
    fn every_named_conductor_has_both_tables() {
        assert_eq!(NamedConductor::names().count(), 71);
        for name in NamedConductor::names() {
            let (eta, k) = NamedConductor::find(name).unwrap().rgb();
            assert!(
                eta.is_finite() && k.is_finite() && eta.min_element() >= 0.0,
                "{name}"
            );
        }
        assert!(NamedConductor::find("Unobtainium").is_none());
    }
}
