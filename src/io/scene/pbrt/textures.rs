//! `Texture "name" "spectrum"|"float" "class" ...`: pbrt-v4's textures as caustic's.
//!
//! pbrt looks an image up at `(s, 1 − t)` with row 0 at the top, `(s, t)` the shape's uv
//! mapped by `uscale`, `vscale`, `udelta`, `vdelta`; caustic's (Mitsuba's) bitmap at `(u, v)`
//! with row 0 at the top. The reader gives meshes the uv `(u, 1 − v)` of the file's, so that a
//! caustic sphere's own uv (`v` from the north pole) is that convention too, and each texture's
//! `to_uv` maps it onto the lookup pbrt makes.

use super::params::{ColorParam, Params};
use super::spectra;
use super::state::{Reader, TexValue, Textures};
use crate::color::Rgb;
use crate::io::scene::suggest::did_you_mean;
use crate::plugin::{Read, Site, Value};
use crate::spectrum::SpectrumUse;
use crate::texture::{
    Bitmap, BitmapOptions, Channels, Checkerboard, FilterType, Texture, Textured, UvTransform,
    WrapMode,
};
use std::sync::Arc;

impl TexValue {
    /// As a plugin property's value.
    pub fn value(&self) -> Value {
        match self {
            TexValue::Constant(c) => Value::Rgb(*c, None),
            TexValue::Texture(t) => Value::Texture(Arc::clone(t)),
        }
    }
}

/// pbrt-v4's texture classes caustic reads.
const CLASSES: &[&str] = &["imagemap", "constant", "checkerboard", "scale", "mix"];

impl Textures {
    /// The texture `name` of the name space `float` (else `spectrum`), given at `at`.
    pub fn get(&self, name: &str, float: bool, at: &Site) -> Read<TexValue> {
        let (space, other) = if float {
            (&self.float, &self.spectrum)
        } else {
            (&self.spectrum, &self.float)
        };
        if let Some(t) = space.get(name) {
            return Ok(t.clone());
        }
        let kind = if float { "float" } else { "spectrum" };
        if other.contains_key(name) {
            return Err(at.problem(format!(
                "the texture \"{name}\" is not a \"{kind}\" texture: this parameter takes one \
                 (pbrt keeps float and spectrum textures apart)"
            )));
        }
        Err(at.problem(format!(
            "no \"{kind}\" texture \"{name}\"{} is defined before this",
            did_you_mean(name, space.keys().map(String::as_str), "\"")
        )))
    }
}

impl Reader {
    /// `Texture "name" "type" "class" params`.
    pub(super) fn texture(
        &mut self,
        name: &str,
        ty: &str,
        class: &str,
        p: &Params,
        at: &Site,
    ) -> Read<()> {
        let float = match ty {
            "float" => true,
            "spectrum" | "color" | "rgb" => false,
            other => {
                return Err(at.problem(format!(
                    "a texture is \"float\" or \"spectrum\", found \"{other}\""
                )));
            }
        };
        let value = match class {
            "constant" => {
                p.check_known(&["value"])?;
                match self.tex_param(p, "value", float, 1.0)? {
                    t @ TexValue::Constant(_) => t,
                    TexValue::Texture(_) => {
                        return Err(p
                            .missing("value")
                            .problem("a \"constant\" texture's `value` is a constant"));
                    }
                }
            }
            "imagemap" => self.imagemap(p, float, at)?,
            "checkerboard" => {
                let mut known = vec!["tex1", "tex2", "dimension"];
                known.extend(MAPPING);
                p.check_known(&known)?;
                if let Some((d, d_at)) = p.integer("dimension")? {
                    if d != 2 {
                        return Err(d_at.problem(
                            "a 3D checkerboard (`dimension` 3) is not supported: caustic's \
                             checkerboard lies on the surface's uv",
                        ));
                    }
                }
                let tex1 = self.tex_param(p, "tex1", float, 1.0)?;
                let tex2 = self.tex_param(p, "tex2", float, 0.0)?;
                let [su, sv, du, dv] = mapping(p)?;
                // pbrt's check of (s, t) is tex1 where ⌊s⌋ + ⌊t⌋ is even; caustic's shows
                // color0 where the fractional parts of the mapped uv are on the same side of
                // ½, so the map halves (s, t) — and t = sv (1 − v) + dv in caustic's uv.
                let to_uv = UvTransform {
                    rows: [[su / 2.0, 0.0, du / 2.0], [0.0, -sv / 2.0, (sv + dv) / 2.0]],
                };
                let color = |t: TexValue| match t {
                    TexValue::Constant(c) => Textured::Constant(c),
                    TexValue::Texture(t) => Textured::Texture(t),
                };
                // caustic's scalar lookup of a checkerboard picks the checks the other way
                // round (as Mitsuba's eval_1 does): a float texture swaps them back.
                let (c0, c1) = if float { (tex2, tex1) } else { (tex1, tex2) };
                TexValue::Texture(Arc::new(Texture::Checkerboard(Checkerboard::new(
                    color(c0),
                    color(c1),
                    to_uv,
                ))))
            }
            "scale" => {
                p.check_known(&["tex", "scale"])?;
                let tex = self.tex_param(p, "tex", float, 1.0)?;
                let scale = self.tex_param(p, "scale", true, 1.0)?;
                match (tex, scale) {
                    (TexValue::Constant(a), TexValue::Constant(b)) => TexValue::Constant(a * b),
                    (TexValue::Texture(t), TexValue::Constant(s))
                    | (TexValue::Constant(s), TexValue::Texture(t)) => scaled(&t, s, at)?,
                    _ => {
                        return Err(at.problem(
                            "a \"scale\" of two varying textures is not supported: caustic \
                             scales a texture by a constant",
                        ));
                    }
                }
            }
            "mix" => {
                p.check_known(&["tex1", "tex2", "amount"])?;
                let a = self.tex_param(p, "tex1", float, 0.0)?;
                let b = self.tex_param(p, "tex2", float, 1.0)?;
                let amount = self.tex_param(p, "amount", true, 0.5)?;
                match (a, b, amount) {
                    (TexValue::Constant(a), TexValue::Constant(b), TexValue::Constant(t)) => {
                        TexValue::Constant(a * (Rgb::ONE - t) + b * t)
                    }
                    (a, _, TexValue::Constant(t)) if t.x == 0.0 => a,
                    (_, b, TexValue::Constant(t)) if t.x == 1.0 => b,
                    _ => {
                        return Err(at.problem(
                            "a \"mix\" of varying textures is not supported: caustic mixes \
                             constants (mix materials with a \"mix\" material instead)",
                        ));
                    }
                }
            }
            other => {
                return Err(at.problem(format!(
                    "the texture class \"{other}\" is not supported{}; caustic reads {}",
                    did_you_mean(other, CLASSES.iter().copied(), "\""),
                    CLASSES.join(", ")
                )));
            }
        };
        p.finish()?;
        let space = if float {
            &mut self.textures.float
        } else {
            &mut self.textures.spectrum
        };
        space.insert(name.to_string(), value);
        Ok(())
    }

    /// A texture parameter: a constant (`float`, `rgb`, `spectrum`) or a named texture;
    /// `default` if left out.
    pub(super) fn tex_param(
        &self,
        p: &Params,
        name: &str,
        float: bool,
        default: f32,
    ) -> Read<TexValue> {
        let Some((c, at)) = p.color(name)? else {
            return Ok(TexValue::Constant(Rgb::splat(default)));
        };
        self.tex_value(&c, &at, float, SpectrumUse::Reflectance)
    }

    /// A colour parameter's value as a texture value, for a parameter read as `usage`.
    pub(super) fn tex_value(
        &self,
        c: &ColorParam,
        at: &Site,
        float: bool,
        usage: SpectrumUse,
    ) -> Read<TexValue> {
        if float && !matches!(c, ColorParam::Grey(_) | ColorParam::Texture(_)) {
            return Err(
                at.problem("this parameter is a float: give a `float` or a float `texture`")
            );
        }
        Ok(match c {
            ColorParam::Grey(v) => TexValue::Constant(Rgb::splat(*v)),
            ColorParam::Rgb(c) => TexValue::Constant(Rgb::from_array(*c)),
            ColorParam::Pairs(pairs) => TexValue::Constant(spectra::pairs_as(pairs, usage)),
            ColorParam::Named(n) if spectra::is_named(n) => {
                return Err(at.problem(format!(
                    "the named spectrum \"{n}\" is not a colour caustic reads here (named \
                     metals are a conductor's `eta` and `k`, glasses a dielectric's `eta`)"
                )));
            }
            ColorParam::Named(file) => {
                let pairs = self.sources.spectrum_file(file, at)?;
                TexValue::Constant(spectra::pairs_as(&pairs, usage))
            }
            ColorParam::Blackbody(_) => {
                return Err(at.problem("a `blackbody` is an emission spectrum, not a reflectance"));
            }
            ColorParam::Texture(name) => self.textures.get(name, float, at)?,
        })
    }

    /// `imagemap`: an image file, looked up as pbrt looks it up.
    fn imagemap(&mut self, p: &Params, float: bool, at: &Site) -> Read<TexValue> {
        let mut known = vec![
            "filename",
            "filter",
            "wrap",
            "maxanisotropy",
            "encoding",
            "invert",
            "scale",
        ];
        known.extend(MAPPING);
        p.check_known(&known)?;
        let Some((file, file_at)) = p.string("filename")? else {
            return Err(p
                .missing("filename")
                .problem("an \"imagemap\" needs its `filename`"));
        };
        let path = self.sources.resolve(file, &file_at)?;
        let filter_type = match p.string("filter")? {
            None => FilterType::Bilinear,
            Some(("bilinear", _)) => FilterType::Bilinear,
            Some(("point", _)) => FilterType::Nearest,
            Some((f @ ("trilinear" | "ewa"), f_at)) => {
                self.warn(
                    &f_at,
                    format!(
                        "the \"{f}\" filter is read as \"bilinear\": caustic does not MIP-map \
                         (distant textures alias a little more)"
                    ),
                );
                FilterType::Bilinear
            }
            Some((other, f_at)) => {
                return Err(f_at.problem(format!(
                    "unknown filter \"{other}\"; pbrt-v4's are \"point\", \"bilinear\", \
                     \"trilinear\", \"ewa\""
                )));
            }
        };
        p.float("maxanisotropy")?;
        let wrap_mode = match p.string("wrap")? {
            None | Some(("repeat", _)) => WrapMode::Repeat,
            Some(("clamp", _)) => WrapMode::Clamp,
            Some((other, w_at)) => {
                return Err(w_at.problem(format!(
                    "the wrap mode \"{other}\" is not supported: caustic repeats or clamps"
                )));
            }
        };
        let raw = match p.string("encoding")? {
            None | Some(("sRGB", _)) => false,
            Some(("linear", _)) => true,
            Some((other, e_at)) => {
                return Err(e_at.problem(format!(
                    "the encoding \"{other}\" is not supported: caustic decodes 8-bit images as \
                     \"sRGB\" or keeps them \"linear\""
                )));
            }
        };
        let [su, sv, du, dv] = mapping(p)?;
        // The lookup pbrt makes, (s, 1 − t), from caustic's uv (u, 1 − v): see the module doc.
        let to_uv = UvTransform {
            rows: [[su, 0.0, du], [0.0, sv, 1.0 - sv - dv]],
        };
        let options = BitmapOptions {
            filter_type,
            wrap_mode,
            to_uv,
            raw,
        };
        let bitmap = Bitmap::from_file(&path, &options)
            .map_err(|e| file_at.problem(format!("cannot read the image: {e}")))?;
        let scale = p.float("scale")?.map_or(1.0, |s| s.0);
        let invert = p.boolean("invert")?.is_some_and(|b| b.0);
        let texture = Arc::new(Texture::Bitmap(bitmap));
        let _ = float;
        if scale == 1.0 && !invert {
            return Ok(TexValue::Texture(texture));
        }
        baked(
            &texture,
            |c| {
                let c = if invert {
                    (Rgb::ONE - c).max(Rgb::ZERO)
                } else {
                    c
                };
                c * scale
            },
            at,
        )
    }
}

/// pbrt's `uv` mapping parameters.
const MAPPING: [&str; 5] = ["mapping", "uscale", "vscale", "udelta", "vdelta"];

/// `uscale`, `vscale`, `udelta`, `vdelta` of the `uv` mapping (the only one caustic reads).
fn mapping(p: &Params) -> Read<[f32; 4]> {
    if let Some((m, at)) = p.string("mapping")? {
        if m != "uv" {
            return Err(at.problem(format!(
                "the mapping \"{m}\" is not supported: caustic's textures use the surface's uv \
                 (pbrt's \"uv\")"
            )));
        }
    }
    let f = |n: &str, d: f32| p.float(n).map(|v| v.map_or(d, |v| v.0));
    Ok([
        f("uscale", 1.0)?,
        f("vscale", 1.0)?,
        f("udelta", 0.0)?,
        f("vdelta", 0.0)?,
    ])
}

/// `t` times `s`: a bitmap's texels multiplied, a checkerboard's checks.
fn scaled(t: &Arc<Texture>, s: Rgb, at: &Site) -> Read<TexValue> {
    match &**t {
        Texture::Checkerboard(c) => {
            let scale = |v: &Textured<Rgb>| -> Read<Textured<Rgb>> {
                Ok(match v {
                    Textured::Constant(c) => Textured::Constant(*c * s),
                    Textured::Texture(t) => match scaled(t, s, at)? {
                        TexValue::Constant(c) => Textured::Constant(c),
                        TexValue::Texture(t) => Textured::Texture(t),
                    },
                })
            };
            Ok(TexValue::Texture(Arc::new(Texture::Checkerboard(
                Checkerboard::new(scale(&c.color0)?, scale(&c.color1)?, c.to_uv),
            ))))
        }
        _ => baked(t, |c| c * s, at),
    }
}

/// A bitmap whose texels are `f` of `t`'s.
fn baked(t: &Arc<Texture>, f: impl Fn(Rgb) -> Rgb, at: &Site) -> Read<TexValue> {
    let Texture::Bitmap(b) = &**t else {
        return Err(at.problem("only image textures and checkerboards can be scaled"));
    };
    let (w, h) = (b.width(), b.height());
    let mut texels = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            let c = f(b.texel(x, y));
            texels.extend([c.x, c.y, c.z]);
        }
    }
    let mut options = *b.options();
    // The texels are linear already.
    options.raw = true;
    let bitmap = Bitmap::from_texels(w, h, Channels::Rgb, texels, &options)
        .map_err(|e| at.problem(format!("cannot scale the image: {e}")))?;
    Ok(TexValue::Texture(Arc::new(Texture::Bitmap(bitmap))))
}
