//! Indices of refraction that vary with wavelength (dispersion): a constant, Cauchy's and
//! Sellmeier's formulas, a table of (nm, index) pairs interpolated linearly, and named glasses
//! with their published Sellmeier coefficients.
//!
//! A scene gives them as text, in TOML and in Mitsuba XML alike (see docs/spectral.md):
//!
//! | text | index |
//! | --- | --- |
//! | `"1.5"` or a number | the constant 1.5 |
//! | `"cauchy: 1.5046, 0.00420"` | Cauchy, `n = A + B/λ² + C/λ⁴`, λ in µm (C optional) |
//! | `"sellmeier: B1, B2, B3, C1, C2, C3"` | Sellmeier, `n² = 1 + Σ Bᵢ λ² / (λ² − Cᵢ)`, λ in µm, Cᵢ in µm² |
//! | `"400:1.53, 550:1.52, 700:1.51"` | tabulated (nm : index), linear between, constant beyond the ends |
//! | `"sf11"`, `"bk7"`, `"diamond"`… | a named glass ([`GLASSES`]) |
//!
//! An RGB render takes one index: a constant as it is, a named glass Mitsuba also knows
//! (`"bk7"`, `"water"`, `"diamond"`, `"fused quartz"`) at Mitsuba's constant, so that Mitsuba
//! scenes render as Mitsuba renders them, and any other dispersive index at its value at
//! [`RGB_WAVELENGTH`] (550 nm), with one warning ([`Ior::warns_in_rgb`]).

use crate::numbers::{finite, list_items};
use std::sync::Arc;

/// The wavelength (nm) at which an RGB render takes a dispersive index: 550 nm, the middle of
/// the visible range and near the peak of the eye's sensitivity (not the sodium d-line,
/// 587.6 nm, at which glass catalogues quote `n_d`).
pub const RGB_WAVELENGTH: f32 = 550.0;

/// Cauchy's formula `n(λ) = A + B/λ² + C/λ⁴`, λ in micrometres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cauchy {
    /// A (the index at infinite wavelength).
    pub a: f64,
    /// B, in µm².
    pub b: f64,
    /// C, in µm⁴.
    pub c: f64,
}

/// Sellmeier's formula `n(λ)² = 1 + Σᵢ Bᵢ λ² / (λ² − Cᵢ)`, λ in micrometres, up to four terms
/// (unused ones have `B = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sellmeier {
    /// The Bᵢ (dimensionless).
    pub b: [f64; 4],
    /// The Cᵢ, in µm² (the squares of the resonance wavelengths).
    pub c: [f64; 4],
}

impl Sellmeier {
    /// The three-term formula most glass catalogues publish.
    pub const fn three(b: [f64; 3], c: [f64; 3]) -> Self {
        Self {
            b: [b[0], b[1], b[2], 0.0],
            c: [c[0], c[1], c[2], 0.0],
        }
    }

    /// The index at `lambda_um` micrometres.
    pub fn at(&self, lambda_um: f64) -> f64 {
        let l2 = lambda_um * lambda_um;
        let sum: f64 = (0..4)
            .filter(|&i| self.b[i] != 0.0)
            .map(|i| self.b[i] * l2 / (l2 - self.c[i]))
            .sum();
        (1.0 + sum).max(1.0).sqrt()
    }
}

/// A named glass (or crystal, or liquid): its Sellmeier coefficients and where they are
/// published.
#[derive(Debug, PartialEq)]
pub struct Glass {
    /// The names it goes by in a scene (lower case; matched without regard to case).
    pub names: &'static [&'static str],
    /// Its dispersion.
    pub sellmeier: Sellmeier,
    /// The constant Mitsuba gives the same name (its `ior.h` table), which an RGB render
    /// keeps; `None` where Mitsuba has no such name.
    pub mitsuba: Option<f32>,
    /// Where the coefficients come from.
    pub source: &'static str,
}

/// The named glasses. Coefficients as published (λ in µm):
/// - **N-BK7**: Schott optical glass data sheet, N-BK7 (n_d = 1.5168).
/// - **fused silica**: I. H. Malitson, "Interspecimen comparison of the refractive index of
///   fused silica", J. Opt. Soc. Am. 55, 1205 (1965) (n_d = 1.4585).
/// - **SF11**: Schott data sheet, SF11 (n_d = 1.78472).
/// - **F2**: Schott data sheet, F2 (n_d = 1.62004).
/// - **water** (20 °C): M. Daimon, A. Masumura, "Measurement of the refractive index of
///   distilled water from the near-infrared region to the ultraviolet region", Appl. Opt. 46,
///   3811 (2007), four terms, their fit at 20.0 °C (n_d = 1.3334 from the fit, 4·10⁻⁴ above
///   the handbook's 1.3330 for water at 20 °C).
/// - **diamond**: F. Peter, "Über Brechungsindizes und Absorptionskonstanten des Diamanten
///   zwischen 644 und 226 mμ", Z. Phys. 15, 358 (1923), two terms (n_d = 2.4175).
/// - **sapphire** (ordinary ray): I. H. Malitson, M. J. Dodge, "Refractive index and
///   birefringence of synthetic sapphire", J. Opt. Soc. Am. 62, 1405 (1972) (n_o = 1.7682 at
///   the d-line).
pub const GLASSES: &[Glass] = &[
    Glass {
        names: &["bk7", "n-bk7"],
        sellmeier: Sellmeier::three(
            [1.039_612_12, 0.231_792_344, 1.010_469_45],
            [0.006_000_698_67, 0.020_017_914_4, 103.560_653],
        ),
        mitsuba: Some(1.5046),
        source: "Schott N-BK7 data sheet",
    },
    Glass {
        names: &["fused silica", "fused quartz"],
        sellmeier: Sellmeier::three(
            [0.696_166_3, 0.407_942_6, 0.897_479_4],
            [
                0.068_404_3 * 0.068_404_3,
                0.116_241_4 * 0.116_241_4,
                9.896_161 * 9.896_161,
            ],
        ),
        mitsuba: Some(1.458),
        source: "Malitson 1965",
    },
    Glass {
        names: &["sf11"],
        sellmeier: Sellmeier::three(
            [1.737_596_95, 0.313_747_346, 1.898_781_01],
            [0.013_188_707, 0.062_306_814_2, 155.236_29],
        ),
        mitsuba: None,
        source: "Schott SF11 data sheet",
    },
    Glass {
        names: &["f2"],
        sellmeier: Sellmeier::three(
            [1.345_333_59, 0.209_073_176, 0.937_357_162],
            [0.009_977_438_71, 0.047_045_076_7, 111.886_764],
        ),
        mitsuba: None,
        source: "Schott F2 data sheet",
    },
    Glass {
        names: &["water"],
        sellmeier: Sellmeier {
            b: [
                5.684_027_565e-1,
                1.726_177_391e-1,
                2.086_189_578e-2,
                1.130_748_688e-1,
            ],
            c: [
                5.101_829_712e-3,
                1.821_153_936e-2,
                2.620_722_293e-2,
                1.069_792_721e1,
            ],
        },
        mitsuba: Some(1.3330),
        source: "Daimon & Masumura 2007, 20 °C",
    },
    Glass {
        names: &["diamond"],
        sellmeier: Sellmeier::three(
            [0.3306, 4.3356, 0.0],
            [0.1750 * 0.1750, 0.1060 * 0.1060, 0.0],
        ),
        mitsuba: Some(2.419),
        source: "Peter 1923",
    },
    Glass {
        names: &["sapphire"],
        sellmeier: Sellmeier::three(
            [1.431_349_3, 0.650_547_13, 5.341_402_1],
            [
                0.072_663_1 * 0.072_663_1,
                0.119_324_2 * 0.119_324_2,
                18.028_251 * 18.028_251,
            ],
        ),
        mitsuba: None,
        source: "Malitson & Dodge 1972, ordinary ray",
    },
];

/// An index of refraction as a function of wavelength.
#[derive(Clone, Debug, PartialEq)]
pub enum Ior {
    /// The same at every wavelength.
    Constant(f32),
    /// Cauchy's formula.
    Cauchy(Cauchy),
    /// Sellmeier's formula.
    Sellmeier(Sellmeier),
    /// (nm, index) pairs, wavelengths increasing, at least two, not all one index: linear
    /// between them, the end values beyond.
    Tabulated(Arc<[(f32, f32)]>),
    /// A named glass.
    Glass(&'static Glass),
}

impl Ior {
    /// The index at `lambda` nanometres.
    pub fn at(&self, lambda: f32) -> f32 {
        let um = f64::from(lambda) * 1e-3;
        match self {
            Self::Constant(n) => *n,
            Self::Cauchy(c) => (c.a + c.b / (um * um) + c.c / (um * um * um * um)) as f32,
            Self::Sellmeier(s) => s.at(um) as f32,
            Self::Glass(g) => g.sellmeier.at(um) as f32,
            Self::Tabulated(table) => {
                let i = table.partition_point(|p| p.0 <= lambda);
                if i == 0 {
                    return table[0].1;
                }
                if i == table.len() {
                    return table[table.len() - 1].1;
                }
                let ((w0, n0), (w1, n1)) = (table[i - 1], table[i]);
                let t = (lambda - w0) / (w1 - w0);
                n0 + (n1 - n0) * t
            }
        }
    }

    /// Whether the index varies with wavelength.
    pub fn is_dispersive(&self) -> bool {
        !matches!(self, Self::Constant(_))
    }

    /// The one index an RGB render takes: a constant as it is, a glass Mitsuba names at
    /// Mitsuba's constant, anything else at [`RGB_WAVELENGTH`].
    pub fn rgb_index(&self) -> f32 {
        match self {
            Self::Constant(n) => *n,
            Self::Glass(Glass {
                mitsuba: Some(n), ..
            }) => *n,
            other => other.at(RGB_WAVELENGTH),
        }
    }

    /// Whether an RGB render, which takes [`Self::rgb_index`], loses something the scene asked
    /// for: true for every dispersive index but the glasses Mitsuba names as constants.
    pub fn warns_in_rgb(&self) -> bool {
        self.is_dispersive()
            && !matches!(
                self,
                Self::Glass(Glass {
                    mitsuba: Some(_),
                    ..
                })
            )
    }

    /// The glass of that name (without regard to case).
    pub fn glass(name: &str) -> Option<Self> {
        let lower = name.trim().to_ascii_lowercase();
        GLASSES
            .iter()
            .find(|g| g.names.contains(&lower.as_str()))
            .map(Self::Glass)
    }

    /// Every glass name, for messages.
    pub fn glass_names() -> impl Iterator<Item = &'static str> + Clone {
        GLASSES.iter().flat_map(|g| g.names.iter().copied())
    }

    /// A table of (nm, index) pairs (checked: increasing wavelengths, at least two, indices
    /// greater than 0); one whose indices are all equal is that constant, exactly.
    pub fn tabulated(pairs: &[(f64, f64)]) -> Result<Self, String> {
        super::check_wavelengths(
            pairs,
            "a tabulated index needs at least two wavelength:index pairs",
        )?;
        if let Some(p) = pairs.iter().find(|p| !(p.1 > 0.0 && p.1.is_finite())) {
            return Err(format!(
                "the index at {} nm must be greater than 0, found {}",
                p.0, p.1
            ));
        }
        if pairs.iter().all(|p| p.1 == pairs[0].1) {
            return Ok(Self::Constant(pairs[0].1 as f32));
        }
        Ok(Self::Tabulated(
            pairs.iter().map(|&(w, n)| (w as f32, n as f32)).collect(),
        ))
    }

    /// Parses an index given as text (see the module documentation); `None` when the text is
    /// none of the forms (the caller then tries its own names), an error when it is one but
    /// is wrong.
    pub fn parse(text: &str) -> Option<Result<Self, String>> {
        let t = text.trim();
        if let Some(g) = Self::glass(t) {
            return Some(Ok(g));
        }
        let lower = t.to_ascii_lowercase();
        if let Some(rest) = lower.strip_prefix("cauchy") {
            return Some(parse_formula(rest, "cauchy", 2..=3).and_then(|v| {
                let c = Cauchy {
                    a: v[0],
                    b: v[1],
                    c: v.get(2).copied().unwrap_or(0.0),
                };
                if c.a <= 0.0 {
                    return Err(format!("Cauchy's A must be greater than 0, found {}", c.a));
                }
                Ok(Self::Cauchy(c))
            }));
        }
        if let Some(rest) = lower.strip_prefix("sellmeier") {
            return Some(parse_formula(rest, "sellmeier", 6..=6).map(|v| {
                Self::Sellmeier(Sellmeier::three([v[0], v[1], v[2]], [v[3], v[4], v[5]]))
            }));
        }
        if let Ok(n) = t.parse::<f64>() {
            return Some(if n > 0.0 && n.is_finite() {
                Ok(Self::Constant(n as f32))
            } else {
                Err(format!("must be greater than 0, found {n}"))
            });
        }
        if t.contains(':') {
            return Some(super::Spectrum::parse(t).and_then(|s| Self::from_spectrum(&s)));
        }
        None
    }

    /// The index a `<spectrum>` gives: a uniform one is that constant.
    pub fn from_spectrum(s: &super::Spectrum) -> Result<Self, String> {
        match s {
            super::Spectrum::Uniform(v) if *v > 0.0 => Ok(Self::Constant(*v as f32)),
            super::Spectrum::Uniform(v) => Err(format!("must be greater than 0, found {v}")),
            super::Spectrum::Sampled(pairs) => Self::tabulated(pairs),
        }
    }

    /// The index's range over the visible wavelengths, for the check that it stays physical.
    pub fn min_over_visible(&self) -> f32 {
        (0..=94)
            .map(|i| self.at(360.0 + 5.0 * i as f32))
            .fold(f32::INFINITY, f32::min)
    }
}

/// The numbers after a formula's name: `: a, b, c` (the colon optional, commas or spaces).
fn parse_formula(
    rest: &str,
    name: &str,
    count: std::ops::RangeInclusive<usize>,
) -> Result<Vec<f64>, String> {
    let rest = rest.trim_start().trim_start_matches(':');
    let values: Vec<f64> = list_items(rest)
        .map(|s| {
            finite(s).ok_or_else(|| format!("{s:?} is not a number in the {name} coefficients"))
        })
        .collect::<Result<_, _>>()?;
    if !count.contains(&values.len()) {
        let want = if count.start() == count.end() {
            format!("{}", count.start())
        } else {
            format!("{} or {}", count.start(), count.end())
        };
        let form = if name == "cauchy" {
            "`cauchy: A, B[, C]` (λ in µm)"
        } else {
            "`sellmeier: B1, B2, B3, C1, C2, C3` (λ in µm, C in µm²)"
        };
        return Err(format!(
            "{name} takes {want} coefficients, found {}: write {form}",
            values.len()
        ));
    }
    Ok(values)
}

/// The indices on the two sides of a dispersive interface.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    /// Inside.
    pub int: Ior,
    /// Outside.
    pub ext: Ior,
}

impl Dispersion {
    /// The interface's indices if either varies with wavelength (`None` otherwise: the
    /// material's one relative index says it all).
    pub fn of(int: Ior, ext: Ior) -> Option<Arc<Self>> {
        (int.is_dispersive() || ext.is_dispersive()).then(|| Arc::new(Self { int, ext }))
    }

    /// The relative index inside over outside at `lambda` nm.
    #[inline]
    pub fn eta(&self, lambda: f32) -> f32 {
        self.int.at(lambda) / self.ext.at(lambda)
    }

    /// Whether an RGB render of it warns ([`Ior::warns_in_rgb`]).
    pub fn warns_in_rgb(&self) -> bool {
        self.int.warns_in_rgb() || self.ext.warns_in_rgb()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sodium d-line, at which glass catalogues quote n_d.
    const D_LINE: f32 = 587.56;

    fn close(ior: &Ior, lambda: f32, expected: f32, tol: f32) {
        let n = ior.at(lambda);
        assert!(
            (n - expected).abs() <= tol,
            "{ior:?} at {lambda} nm: {n}, published {expected}"
        );
    }

    #[test]
    fn named_glasses_match_their_published_indices() {
        // n_d from the catalogues and papers cited in GLASSES, to their last digit.
        close(&Ior::glass("BK7").unwrap(), D_LINE, 1.5168, 1e-4);
        close(&Ior::glass("fused silica").unwrap(), D_LINE, 1.4585, 1e-4);
        close(&Ior::glass("sf11").unwrap(), D_LINE, 1.78472, 1e-4);
        close(&Ior::glass("F2").unwrap(), D_LINE, 1.62004, 1e-4);
        // The fit of Daimon & Masumura runs 4e-4 above the handbook value 1.3330.
        close(&Ior::glass("water").unwrap(), D_LINE, 1.3330, 5e-4);
        close(&Ior::glass("diamond").unwrap(), D_LINE, 2.4175, 1e-3);
        close(&Ior::glass("sapphire").unwrap(), D_LINE, 1.7682, 2e-4);
        // N-BK7 at the F (486.13 nm) and C (656.27 nm) lines: 1.52238 and 1.51432 (Schott).
        let bk7 = Ior::glass("n-bk7").unwrap();
        close(&bk7, 486.13, 1.52238, 1e-4);
        close(&bk7, 656.27, 1.51432, 1e-4);
        // Every glass is normally dispersive over the visible range: the index falls.
        for g in GLASSES {
            let ior = Ior::Glass(g);
            assert!(
                ior.at(400.0) > ior.at(550.0) && ior.at(550.0) > ior.at(700.0),
                "{g:?}"
            );
        }
    }

    #[test]
    fn cauchy_and_sellmeier_formulas_evaluate_as_written() {
        // BK7's two-term Cauchy fit (A = 1.5046, B = 0.00420 µm²): 1.5046 + 0.0042 / 0.5876².
        let c = Ior::parse("cauchy: 1.5046, 0.00420").unwrap().unwrap();
        close(&c, D_LINE, 1.5046 + 0.0042 / (0.58756 * 0.58756), 1e-6);
        let c3 = Ior::parse("Cauchy 1.5, 0.004, 0.0001").unwrap().unwrap();
        close(&c3, 500.0, 1.5 + 0.004 / 0.25 + 0.0001 / 0.0625, 1e-6);
        // Sellmeier given as text equals the named glass it copies.
        let s = Ior::parse(
            "sellmeier: 1.03961212, 0.231792344, 1.01046945, 0.00600069867, 0.0200179144, \
             103.560653",
        )
        .unwrap()
        .unwrap();
        close(&s, D_LINE, 1.5168, 1e-4);
        assert!(Ior::parse("sellmeier: 1, 2").unwrap().is_err());
        assert!(Ior::parse("cauchy: x, 1").unwrap().is_err());
        assert!(Ior::parse("cauchy: -1, 0.1").unwrap().is_err());
    }

    #[test]
    fn tables_interpolate_linearly_and_a_flat_one_is_the_constant() {
        let t = Ior::parse("400:1.53, 550:1.52, 700:1.51").unwrap().unwrap();
        assert!(t.is_dispersive() && t.warns_in_rgb());
        close(&t, 475.0, 1.525, 1e-6);
        close(&t, 300.0, 1.53, 0.0);
        close(&t, 800.0, 1.51, 0.0);
        assert_eq!(t.rgb_index(), 1.52);
        let flat = Ior::parse("400:1.52, 700:1.52").unwrap().unwrap();
        assert_eq!(flat, Ior::Constant(1.52));
        assert_eq!(flat.at(433.3), 1.52);
        assert!(Ior::parse("400:1.5, 300:1.4").unwrap().is_err());
        assert!(Ior::parse("400:1.5, 500:-1").unwrap().is_err());
        assert!(Ior::parse("unobtainium").is_none());
    }

    #[test]
    fn mitsubas_names_keep_mitsubas_constants_in_rgb() {
        let bk7 = Ior::glass("bk7").unwrap();
        assert_eq!(bk7.rgb_index(), 1.5046);
        assert!(bk7.is_dispersive() && !bk7.warns_in_rgb());
        let sf11 = Ior::glass("sf11").unwrap();
        assert!(sf11.warns_in_rgb());
        assert_eq!(sf11.rgb_index(), sf11.at(550.0));
        let d = Dispersion::of(sf11, Ior::Constant(1.0)).unwrap();
        assert!(d.eta(450.0) > d.eta(650.0));
        assert!(Dispersion::of(Ior::Constant(1.5), Ior::Constant(1.0)).is_none());
    }
}
