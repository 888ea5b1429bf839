//! pbrt's colours and spectra in caustic's RGB: `rgb`, `blackbody`, wavelength–value pairs,
//! and pbrt-v4's named spectra (`"metal-Cu-eta"`, `"glass-BK7"`, `"stdillum-D65"`).
//!
//! pbrt-v4 renders spectrally and writes RGB through a sensor whose default (`"cie1931"`)
//! maps an illuminant spectrum of unit luminance to its sRGB colour of luminance 1. Its lights
//! divide every emission spectrum by its luminance (`scale /= SpectrumToPhotometric(L)`), and
//! an `rgb` emission is the colour space's illuminant (D65) times the RGB's reflectance-like
//! spectrum, whose luminance division is taken on the illuminant alone: so in RGB terms
//! an `rgb L` stays that RGB, a `blackbody` is its colour at luminance 1, and a spectrum given
//! by pairs is its colour scaled to luminance 1.

use super::params::ColorParam;
use crate::color::Rgb;
use crate::plugin::{Read, Site};
use crate::spectrum::{NamedConductor, Spectrum, SpectrumUse, cie, list_to_srgb};

/// pbrt-v4's named glasses and their index at the helium d line (587.56 nm, the index glass
/// catalogues quote), the single value an RGB renderer reads for the dispersive spectrum.
/// pbrt's `glass-F5`, `-F10`, `-F11` hold Schott's SF5, SF10 and SF11.
pub const GLASSES: &[(&str, f32)] = &[
    ("glass-BK7", 1.5168),
    ("glass-BAF10", 1.6700),
    ("glass-FK51A", 1.4866),
    ("glass-LASF9", 1.8503),
    ("glass-F5", 1.6727),
    ("glass-F10", 1.7283),
    ("glass-F11", 1.7847),
];

/// The wavelength at which a dispersive index given by pairs is read, nm (the d line).
pub const D_LINE_NM: f64 = 587.56;

/// pbrt-v4's named metals (`metal-<name>-eta`, `metal-<name>-k`) that Mitsuba's measured
/// tables (caustic's named conductors) also have, by pbrt's name and Mitsuba's.
pub const METALS: &[(&str, &str)] = &[
    ("Ag", "Ag"),
    ("Al", "Al"),
    ("Au", "Au"),
    ("Cu", "Cu"),
    ("MgO", "MgO"),
    ("TiO2", "TiO2"),
];

/// The linear sRGB of an emission spectrum of wavelength–value pairs, scaled to luminance 1
/// (pbrt-v4's lights' normalisation); `None` if it has no luminance.
fn unit_luminance(w: &[f64], v: &[f64]) -> Option<Rgb> {
    let c = list_to_srgb(w, v, false, false);
    let rgb = Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32);
    let y = crate::color::luminance(rgb);
    (y > 0.0 && y.is_finite()).then(|| rgb / y)
}

/// Planck's law at `lambda` nm and `t` kelvin (any constant factor: the result is normalised).
fn planck(lambda: f64, t: f64) -> f64 {
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.626_070_15e-34;
    const KB: f64 = 1.380_649e-23;
    let l = lambda * 1e-9;
    (2.0 * H * C * C) / (l.powi(5) * ((H * C / (l * KB * t)).exp_m1()))
}

/// The colour of a blackbody at `t` kelvin at luminance 1: pbrt-v4's `blackbody` emission.
pub fn blackbody(t: f32, at: &Site) -> Read<Rgb> {
    let w: Vec<f64> = (0..=470).map(|i| cie::MIN + f64::from(i)).collect();
    let v: Vec<f64> = w.iter().map(|&l| planck(l, f64::from(t))).collect();
    unit_luminance(&w, &v).ok_or_else(|| {
        at.problem(format!(
            "a blackbody at {t} K has no visible light: give a temperature of at least a few \
             hundred kelvin"
        ))
    })
}

/// An emitted colour (a light's `L` or `I`) as pbrt-v4 renders it in RGB.
pub fn illuminant(
    c: &ColorParam,
    at: &Site,
    read_file: impl Fn(&str) -> Read<Vec<(f64, f64)>>,
) -> Read<Rgb> {
    let pairs = |pairs: &[(f64, f64)]| {
        let w: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        let v: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        unit_luminance(&w, &v).ok_or_else(|| {
            at.problem("this emission spectrum has no visible light (its luminance is 0)")
        })
    };
    let rgb = match c {
        ColorParam::Rgb(c) => Rgb::from_array(*c),
        ColorParam::Grey(v) => Rgb::splat(*v),
        ColorParam::Blackbody(t) => blackbody(*t, at)?,
        ColorParam::Pairs(p) => pairs(p)?,
        ColorParam::Named(name) if name == "stdillum-D65" => {
            let w: Vec<f64> = (0..cie::SAMPLES)
                .map(|i| cie::MIN + (cie::MAX - cie::MIN) * i as f64 / (cie::SAMPLES - 1) as f64)
                .collect();
            let v: Vec<f64> = cie::D65.iter().map(|&x| f64::from(x)).collect();
            unit_luminance(&w, &v).expect("D65 has luminance")
        }
        ColorParam::Named(name) if is_named(name) => {
            return Err(at.problem(format!(
                "the named spectrum \"{name}\" is not an illuminant caustic has; of pbrt's named \
                 illuminants it reads \"stdillum-D65\" (or give `rgb`, `blackbody` or \
                 wavelength–value pairs)"
            )));
        }
        ColorParam::Named(file) => pairs(&read_file(file)?)?,
        ColorParam::Texture(_) => {
            return Err(at.problem("caustic's lights take a constant colour here, not a texture"));
        }
    };
    if rgb.min_element() < 0.0 || !rgb.is_finite() {
        return Err(at.problem(format!(
            "an emitted colour must be at least 0 in every channel, found ({}, {}, {})",
            rgb.x, rgb.y, rgb.z
        )));
    }
    Ok(rgb)
}

/// Whether `name` has the form of one of pbrt-v4's named spectra (not a file).
pub fn is_named(name: &str) -> bool {
    [
        "metal-",
        "glass-",
        "stdillum-",
        "illum-",
        "canon_",
        "nikon_",
        "sony_",
    ]
    .iter()
    .any(|p| name.starts_with(p))
}

/// A named metal's complex index in RGB, from `"metal-<name>-eta"` or `"metal-<name>-k"`
/// (`part` is `eta` or `k`), as caustic's named conductors have it.
pub fn metal(name: &str, part: &str, at: &Site) -> Read<Rgb> {
    let metal = name
        .strip_prefix("metal-")
        .and_then(|n| n.strip_suffix(&format!("-{part}")));
    let Some(metal) = metal else {
        return Err(at.problem(format!(
            "\"{name}\" is not a metal's `{part}` spectrum; pbrt names them \"metal-Cu-{part}\" and \
             so on"
        )));
    };
    let Some((_, mitsuba)) = METALS.iter().find(|(p, _)| *p == metal) else {
        let names: Vec<String> = METALS
            .iter()
            .map(|(p, _)| format!("\"metal-{p}-{part}\""))
            .collect();
        return Err(at.problem(format!(
            "caustic has no measured tables for \"{name}\" (pbrt-v4's {metal}); it reads {}; or give \
             `rgb eta` and `rgb k`",
            names.join(", ")
        )));
    };
    let conductor = NamedConductor::find(mitsuba).expect("the metals table names known conductors");
    let (eta, k) = conductor.rgb();
    Ok(if part == "eta" { eta } else { k })
}

/// A non-emitted colour (a reflectance or a conductor's η, k given as a spectrum) as pbrt-v4
/// renders it under its white: wavelength–value pairs converted as Mitsuba's RGB modes
/// convert them (under D65), reflectances clamped to [0, 1].
pub fn pairs_as(pairs: &[(f64, f64)], usage: SpectrumUse) -> Rgb {
    Spectrum::Sampled(pairs.to_vec()).to_rgb(usage)
}

/// The index of refraction pbrt's `eta` gives, read at a single wavelength where it is a
/// spectrum (named glass or pairs), with the warning that says so.
pub fn index(
    c: &ColorParam,
    at: &Site,
    read_file: impl Fn(&str) -> Read<Vec<(f64, f64)>>,
) -> Read<(f32, Option<String>)> {
    let (eta, warning) = match c {
        ColorParam::Grey(v) => (*v, None),
        ColorParam::Named(name) if name.starts_with("glass-") => {
            let Some((_, n)) = GLASSES.iter().find(|(g, _)| g == name) else {
                let names: Vec<&str> = GLASSES.iter().map(|g| g.0).collect();
                return Err(at.problem(format!(
                    "unknown glass \"{name}\"{}; pbrt-v4 names {}",
                    crate::io::scene::suggest::did_you_mean(name, names.iter().copied(), "\""),
                    names.join(", ")
                )));
            };
            (
                *n,
                Some(format!(
                    "\"{name}\" is dispersive: caustic renders in RGB and reads it at one \
                     wavelength, its d-line index {n} (587.6 nm); no dispersion"
                )),
            )
        }
        ColorParam::Named(name) if is_named(name) => {
            return Err(at.problem(format!(
                "\"{name}\" is not a glass: an index of refraction is a number, a named glass \
                 (\"glass-BK7\") or wavelength–value pairs"
            )));
        }
        ColorParam::Pairs(_) | ColorParam::Named(_) => {
            let pairs = match c {
                ColorParam::Pairs(p) => p.clone(),
                ColorParam::Named(file) => read_file(file)?,
                _ => unreachable!(),
            };
            let n = interpolate(&pairs, D_LINE_NM) as f32;
            (
                n,
                Some(format!(
                    "this index of refraction is a spectrum: caustic renders in RGB and reads it \
                     at 587.6 nm, {n}; no dispersion"
                )),
            )
        }
        ColorParam::Rgb(_) | ColorParam::Blackbody(_) | ColorParam::Texture(_) => {
            return Err(at.problem(
                "an index of refraction is a `float` or a `spectrum` (a named glass or \
                 wavelength–value pairs), as in pbrt-v4",
            ));
        }
    };
    if !(eta > 0.0 && eta.is_finite()) {
        return Err(at.problem(format!(
            "an index of refraction is greater than 0, found {eta}"
        )));
    }
    Ok((eta, warning))
}

/// The piecewise-linear value of `pairs` at `lambda`, held constant beyond its ends.
fn interpolate(pairs: &[(f64, f64)], lambda: f64) -> f64 {
    let i = pairs.partition_point(|p| p.0 <= lambda);
    if i == 0 {
        return pairs[0].1;
    }
    if i == pairs.len() {
        return pairs[pairs.len() - 1].1;
    }
    let (a, b) = (pairs[i - 1], pairs[i]);
    a.1 + (b.1 - a.1) * (lambda - a.0) / (b.0 - a.0)
}

/// The wavelength–value pairs of a spectrum file as pbrt reads one: numbers separated by white
/// space, `#` comments, taken two by two.
pub fn parse_spectrum_file(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut numbers = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for word in line.split(|c: char| c.is_whitespace() || c == ',') {
            if word.is_empty() {
                continue;
            }
            let v: f64 = word
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| format!("line {}: {word:?} is not a number", n + 1))?;
            numbers.push(v);
        }
    }
    if numbers.len() < 4 || numbers.len() % 2 != 0 {
        return Err(format!(
            "a spectrum file holds wavelength–value pairs, at least two; found {} numbers",
            numbers.len()
        ));
    }
    let pairs: Vec<(f64, f64)> = numbers.chunks(2).map(|c| (c[0], c[1])).collect();
    if let Some(w) = pairs.windows(2).find(|w| w[1].0 <= w[0].0) {
        return Err(format!(
            "the wavelengths must increase ({} nm, then {} nm)",
            w[0].0, w[1].0
        ));
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at() -> Site {
        Site {
            file: 0,
            offset: 0,
            field: "L".into(),
        }
    }

    fn no_file(_: &str) -> Read<Vec<(f64, f64)>> {
        panic!("no file is read")
    }

    #[test]
    fn blackbodies_have_unit_luminance_and_redden_as_they_cool() {
        let warm = blackbody(2700.0, &at()).unwrap();
        let d65ish = blackbody(6504.0, &at()).unwrap();
        let hot = blackbody(12000.0, &at()).unwrap();
        for c in [warm, d65ish, hot] {
            assert!((crate::color::luminance(c) - 1.0).abs() < 1e-4, "{c}");
        }
        assert!(warm.x > warm.z * 2.0, "2700 K is orange: {warm}");
        assert!(hot.z > hot.x, "12000 K is blue: {hot}");
        // 6504 K is close to D65, sRGB's white: nearly grey.
        assert!(
            (d65ish.x - d65ish.z).abs() < 0.1 && (d65ish.x - 1.0).abs() < 0.1,
            "{d65ish}"
        );
    }

    #[test]
    fn an_rgb_emission_stays_that_rgb_and_d65_is_white() {
        let c = illuminant(&ColorParam::Rgb([1.0, 2.0, 3.0]), &at(), no_file).unwrap();
        assert_eq!(c, Rgb::new(1.0, 2.0, 3.0));
        let d65 = illuminant(&ColorParam::Named("stdillum-D65".into()), &at(), no_file).unwrap();
        assert!((d65 - Rgb::ONE).abs().max_element() < 0.02, "{d65}");
        // A flat spectrum is the equal-energy white, at luminance 1.
        let flat = illuminant(
            &ColorParam::Pairs(vec![(300.0, 7.0), (900.0, 7.0)]),
            &at(),
            no_file,
        )
        .unwrap();
        assert!((crate::color::luminance(flat) - 1.0).abs() < 1e-4, "{flat}");
        assert!(illuminant(&ColorParam::Named("stdillum-F1".into()), &at(), no_file).is_err());
    }

    #[test]
    fn glasses_and_index_spectra_read_at_the_d_line() {
        let (n, w) = index(&ColorParam::Named("glass-BK7".into()), &at(), no_file).unwrap();
        assert_eq!(n, 1.5168);
        assert!(w.unwrap().contains("dispersion"));
        let (n, w) = index(&ColorParam::Grey(1.33), &at(), no_file).unwrap();
        assert_eq!((n, w), (1.33, None));
        let (n, _) = index(
            &ColorParam::Pairs(vec![(500.0, 1.6), (600.0, 1.5)]),
            &at(),
            no_file,
        )
        .unwrap();
        assert!((n - (1.6 - 0.1 * 0.8756)).abs() < 1e-5, "{n}");
        let e = index(&ColorParam::Named("glass-BK8".into()), &at(), no_file).unwrap_err();
        assert!(
            e.message.contains("did you mean \"glass-BK7\""),
            "{}",
            e.message
        );
    }

    #[test]
    fn metals_come_from_the_measured_tables() {
        let eta = metal("metal-Cu-eta", "eta", &at()).unwrap();
        let k = metal("metal-Cu-k", "k", &at()).unwrap();
        let (m_eta, m_k) = NamedConductor::find("Cu").unwrap().rgb();
        assert_eq!((eta, k), (m_eta, m_k));
        // Copper reflects red more than blue: its k is larger in red.
        assert!(k.x > k.z);
        assert!(metal("metal-CuZn-eta", "eta", &at()).is_err());
        assert!(metal("metal-Cu-k", "eta", &at()).is_err());
    }

    #[test]
    fn spectrum_files_are_pairs() {
        assert_eq!(
            parse_spectrum_file("# c\n400 1\n500 2 # x\n").unwrap(),
            vec![(400.0, 1.0), (500.0, 2.0)]
        );
        assert!(parse_spectrum_file("400 1 500").is_err());
        assert!(parse_spectrum_file("500 1 400 2").is_err());
    }
}
