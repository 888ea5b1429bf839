//! Colour values as Mitsuba 0.6's parser reads them, in its default RGB build (three spectral
//! samples, linear sRGB primaries): each becomes the `<rgb>` of the same three numbers.
//!
//! | 0.6 element | becomes |
//! | --- | --- |
//! | `<rgb value="r, g, b">`, `<rgb value="g">` | itself (exact) |
//! | `<rgb value="#rrggbb">` | the bytes over 255, linear (exact, as 0.6 reads it) |
//! | `<srgb value="…">` (numbers or `#rrggbb`) | decoded with the sRGB curve (exact) |
//! | `<spectrum value="v">` | `<rgb value="v">`: 0.6's flat spectrum is grey even on an emitter (exact; Mitsuba 3 makes it the equal-energy white) |
//! | `<spectrum value="r, g, b">` | `<rgb>` (0.6's RGB build reads three numbers as its three samples) |
//! | `<spectrum value="λ:v, …">`, `<spectrum filename>` | integrated against the CIE curves without an illuminant, as 0.6's RGB build does for every spectrum (Mitsuba 3 weighs reflectances by D65); a reflectance then clamped to [0, 1] (a warning when it is) |
//! | `<blackbody temperature="T" scale="s">` | Planck's radiance in W/(m²·sr·nm) times `s`, integrated alike |
//!
//! The `intent` attribute (`reflectance`, `illuminant`) only matters in a spectral build: it is
//! removed.

use super::{NodeId, Outcome, Upgrade};
use crate::io::scene::mitsuba::document::Read;
use crate::numbers::{finite, list_items};
use crate::spectrum::{Spectrum, list_to_srgb};
use crate::texture::srgb_to_linear;

impl Upgrade<'_> {
    /// A 0.6 colour element, as the `<rgb>` (or `<spectrum>`) the readers take.
    pub(super) fn value(&mut self, id: NodeId, parent: Option<NodeId>) -> Read<Outcome> {
        let tag = self.tag(id).to_string();
        self.remove_attr(id, "intent");
        match tag.as_str() {
            "rgb" | "srgb" => {
                let value = self.attr(id, "value").unwrap_or("").trim().to_string();
                let decode = tag == "srgb";
                let rgb = if let Some(hex) = value.strip_prefix('#') {
                    let bytes = u32::from_str_radix(hex, 16)
                        .ok()
                        .filter(|_| hex.len() == 6)
                        .ok_or_else(|| {
                            self.attr_loc(id, "value").problem(format!(
                                "an HTML colour must be `#` and six hexadecimal digits, found \
                                 {value:?}"
                            ))
                        })?;
                    [16, 8, 0].map(|shift| ((bytes >> shift) & 0xff) as f32 / 255.0)
                } else if decode {
                    let numbers = self.numbers(id, &value)?;
                    match numbers.as_slice() {
                        [g] => [*g; 3],
                        [r, g, b] => [*r, *g, *b],
                        _ => {
                            return Err(self.attr_loc(id, "value").problem(format!(
                                "an <srgb> takes one or three numbers or `#rrggbb`, found {value:?}"
                            )));
                        }
                    }
                } else {
                    // A linear <rgb> of numbers is Mitsuba 3's as it is.
                    return Ok(Outcome::Keep);
                };
                let rgb = if decode { rgb.map(srgb_to_linear) } else { rgb };
                self.make_rgb(id, rgb);
                Ok(Outcome::Keep)
            }
            "spectrum" => {
                let value = self.attr(id, "value").unwrap_or("").trim().to_string();
                if self.attr(id, "filename").is_some() || value.contains(':') {
                    return self.sampled_spectrum(id, parent);
                }
                let numbers = self.numbers(id, &value)?;
                match numbers.as_slice() {
                    [v] => self.make_rgb(id, [*v; 3]),
                    [r, g, b] => self.make_rgb(id, [*r, *g, *b]),
                    _ => {
                        return Err(self.attr_loc(id, "value").problem(format!(
                            "a Mitsuba 0.6 <spectrum> takes one number, three (its RGB build's \
                             samples) or wavelength:value pairs, found {} numbers in {value:?}",
                            numbers.len()
                        )));
                    }
                }
                Ok(Outcome::Keep)
            }
            _ => {
                // <blackbody temperature="5000K" scale="1"/>
                let Some(t) = self.attr(id, "temperature").map(str::to_string) else {
                    return Err(self.problem(id, "<blackbody> is missing its `temperature`"));
                };
                let kelvin = t
                    .trim()
                    .trim_end_matches(['K', 'k'])
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|k| k.is_finite() && *k > 0.0)
                    .ok_or_else(|| {
                        self.attr_loc(id, "temperature").problem(format!(
                            "`temperature` must be a positive number of kelvins (\"5000K\"), \
                             found {t:?}"
                        ))
                    })?;
                let scale = match self.attr(id, "scale").map(str::to_string) {
                    None => 1.0,
                    Some(s) => self.attr_number(id, "scale", &s)?,
                };
                let rgb = blackbody_rgb(kelvin).map(|c| (c * scale) as f32);
                self.remove_attr(id, "temperature");
                self.remove_attr(id, "scale");
                self.make_rgb(id, rgb);
                Ok(Outcome::Keep)
            }
        }
    }

    /// A `<spectrum>` of wavelength:value pairs or an `.spd` file, as Mitsuba 0.6's RGB build
    /// converts it: integrated against the CIE matching functions without an illuminant,
    /// whatever it describes (Mitsuba 3 weights reflectances by D65). A reflectance is then
    /// clamped to [0, 1], with a warning when that changes it; anything else to at least 0.
    /// A spectrum that does not parse is left for the reader to report.
    fn sampled_spectrum(&mut self, id: NodeId, parent: Option<NodeId>) -> Read<Outcome> {
        let spectrum = if let Some(file) = self.attr(id, "filename").map(str::to_string) {
            let Ok(path) = self.doc.resolve(&file, self.node(id).file) else {
                return Ok(Outcome::Keep);
            };
            let Ok(text) = std::fs::read_to_string(path) else {
                return Ok(Outcome::Keep);
            };
            Spectrum::parse_spd(&text)
        } else {
            Spectrum::parse(self.attr(id, "value").unwrap_or(""))
        };
        let Ok(Spectrum::Sampled(pairs)) = spectrum else {
            return Ok(Outcome::Keep);
        };
        let (w, v): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let rgb = list_to_srgb(&w, &v, false, false).map(|c| c as f32);
        let name = self.attr(id, "name").unwrap_or("").to_string();
        let emitted = parent.is_some_and(|p| self.tag(p) == "emitter");
        let unbounded = emitted || matches!(name.as_str(), "eta" | "k");
        let rgb = if unbounded {
            rgb
        } else {
            let clamped = rgb.map(|c| c.clamp(0.0, 1.0));
            if clamped != rgb {
                self.warn(
                    id,
                    format!(
                        "the spectrum's RGB ({}, {}, {}) is clamped to [0, 1] for a reflectance",
                        rgb[0], rgb[1], rgb[2]
                    ),
                );
            }
            clamped
        };
        self.remove_attr(id, "filename");
        self.make_rgb(id, rgb);
        Ok(Outcome::Keep)
    }

    /// The numbers of a value, separated by commas and/or spaces.
    fn numbers(&self, id: NodeId, value: &str) -> Read<Vec<f32>> {
        list_items(value)
            .map(|t| {
                finite(t).ok_or_else(|| {
                    self.attr_loc(id, "value")
                        .problem(format!("{t:?} is not a number, in {value:?}"))
                })
            })
            .collect()
    }

    /// Turns `id` into `<rgb name=".." value="r, g, b"/>`.
    fn make_rgb(&mut self, id: NodeId, rgb: [f32; 3]) {
        let value = format!("{}, {}, {}", rgb[0], rgb[1], rgb[2]);
        self.doc.nodes[id as usize].tag = "rgb".to_string();
        self.set_attr(id, "value", &value);
    }
}

impl Upgrade<'_> {
    /// The colour of a parameter holding a constant (an `<rgb>` of numbers, a `<float>`), if it
    /// is one (after its own upgrade).
    pub(super) fn constant_color(&self, p: NodeId) -> Option<[f32; 3]> {
        let value = self.attr(p, "value")?;
        let numbers = self.numbers(p, value).ok()?;
        match (self.tag(p), numbers.as_slice()) {
            ("rgb" | "float" | "integer", [g]) => Some([*g; 3]),
            ("rgb", [r, g, b]) => Some([*r, *g, *b]),
            _ => None,
        }
    }
}

/// Planck's law: the spectral radiance of a blackbody at `kelvin`, in W/(m²·sr·nm), in linear
/// sRGB (integrated as an emitted spectrum at every nanometre of 360–830 nm).
fn blackbody_rgb(kelvin: f64) -> [f64; 3] {
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.626_070_15e-34;
    const K: f64 = 1.380_649e-23;
    let wavelengths: Vec<f64> = (360..=830).map(f64::from).collect();
    let values: Vec<f64> = wavelengths
        .iter()
        .map(|&nm| {
            let l = nm * 1e-9;
            let radiance = 2.0 * H * C * C / (l.powi(5) * ((H * C / (l * K * kelvin)).exp() - 1.0));
            radiance * 1e-9
        })
        .collect();
    list_to_srgb(&wavelengths, &values, false, false)
}

#[cfg(test)]
mod tests {
    use super::blackbody_rgb;

    #[test]
    fn a_blackbody_near_6500_k_is_nearly_white_and_hotter_is_bluer() {
        let [r, g, b] = blackbody_rgb(6500.0);
        assert!(
            (r / g - 1.0).abs() < 0.15 && (b / g - 1.0).abs() < 0.15,
            "{r} {g} {b}"
        );
        let [r2, _, b2] = blackbody_rgb(3000.0);
        assert!(r2 > b2);
    }
}
