//! `<texture>`: Mitsuba's `bitmap` and `checkerboard` as caustic's textures, for the BSDF
//! parameters that take one (a nested `<texture name="reflectance" ...>` or a `<ref
//! name="reflectance" id=".."/>` to a texture defined elsewhere, read once however often it is
//! referenced).

use super::xml::{El, Loc, Props, Read};
use super::{Reader, plugin_type, resolve_file};
use crate::color::Rgb;
use crate::spectrum::SpectrumUse;
use crate::texture::{
    Bitmap, BitmapOptions, Checkerboard, ColorValue, ScalarValue, Texture, Textured, UvTransform,
};
use glam::Affine3A;
use std::sync::Arc;

/// A 3D `to_uv` transform as Mitsuba reduces it to one of texture coordinates: its x–y block
/// and translation.
fn uv_transform(m: Affine3A) -> UvTransform {
    let c = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis];
    let t = m.translation;
    let rows: [[f32; 4]; 4] = [
        [c[0].x, c[1].x, c[2].x, t.x],
        [c[0].y, c[1].y, c[2].y, t.y],
        [c[0].z, c[1].z, c[2].z, t.z],
        [0.0, 0.0, 0.0, 1.0],
    ];
    UvTransform::from_matrix4(rows)
}

impl Reader {
    /// The texture a `<texture>` element describes, read once.
    pub(super) fn texture(&mut self, el: El) -> Read<Arc<Texture>> {
        if let Some(t) = self.textures.get(&el.id()) {
            return Ok(t.clone());
        }
        let texture = Arc::new(self.texture_inner(el)?);
        self.textures.insert(el.id(), texture.clone());
        Ok(texture)
    }

    fn texture_inner(&mut self, el: El) -> Read<Texture> {
        let kind = plugin_type(
            &el,
            "texture",
            &["bitmap", "checkerboard"],
            &[
                (
                    "mesh_attribute",
                    "caustic's meshes carry no per-vertex attributes",
                ),
                ("volume", "caustic has no volumes"),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let to_uv = props
            .transform("to_uv")?
            .map_or(UvTransform::IDENTITY, |(m, _)| uv_transform(m));
        let texture = match kind {
            "bitmap" => {
                let Some((name, loc)) = props.string("filename")? else {
                    return Err(props
                        .missing("string", "filename")
                        .problem("a \"bitmap\" <texture> needs its `filename`"));
                };
                let path = resolve_file(&el, name, &loc)?;
                let mut options = BitmapOptions {
                    to_uv,
                    ..BitmapOptions::default()
                };
                if let Some((f, loc)) = props.string("filter_type")? {
                    options.filter_type = f
                        .parse()
                        .map_err(|e| loc.problem(format!("`filter_type`: {e}")))?;
                }
                if let Some((w, loc)) = props.string("wrap_mode")? {
                    options.wrap_mode = w
                        .parse()
                        .map_err(|e| loc.problem(format!("`wrap_mode`: {e}")))?;
                }
                options.raw = props.boolean("raw")?.is_some_and(|(b, _)| b);
                if let Some((format, loc)) = props.string("format")? {
                    if !["variant", "auto", "uint8", "float16", "float32"].contains(&format) {
                        return Err(loc.problem(format!(
                            "unknown `format` {format:?}: Mitsuba has \"variant\", \"auto\", \
                             \"uint8\", \"float16\" and \"float32\""
                        )));
                    }
                    if format != "variant" && format != "float32" {
                        self.warn(
                            &loc,
                            format!(
                                "texel storage `format` {format:?} is approximated: caustic keeps \
                                 texels as 32-bit floats (Mitsuba's \"variant\")"
                            ),
                        );
                    }
                }
                let bitmap = Bitmap::from_file(&path, &options)
                    .map_err(|e| loc.problem(format!("cannot read the texture: {e}")))?;
                Texture::Bitmap(bitmap)
            }
            _ => {
                let color0 = self.color_value(&props, "color0", 0.4, SpectrumUse::Reflectance)?;
                let color1 = self.color_value(&props, "color1", 0.2, SpectrumUse::Reflectance)?;
                Texture::Checkerboard(Checkerboard::new(color0, color1, to_uv))
            }
        };
        props.finish()?;
        Ok(texture)
    }

    /// A colour parameter that may be a texture (Mitsuba's `props.texture(name)`): a
    /// `<texture>`, or a constant (`<rgb>`, `<float>`, `<spectrum>`, converted for `usage`),
    /// `default` (grey) when left out. A constant reflectance must lie in [0, 1].
    pub(super) fn color_value(
        &mut self,
        props: &Props,
        name: &'static str,
        default: f32,
        usage: SpectrumUse,
    ) -> Read<ColorValue> {
        if let Some((el, _)) = props.texture(name) {
            return Ok(Textured::Texture(self.texture(el)?));
        }
        match props.color_as(name, usage)? {
            None => Ok(Rgb::splat(default).into()),
            Some((c, loc)) => {
                check_color(c, &loc, name, usage)?;
                Ok(c.into())
            }
        }
    }

    /// A scalar parameter that may be a texture (its lookups are Mitsuba's `eval_1`: a colour
    /// texture's luminance), or a `<float>`; with whether it was given at all.
    pub(super) fn scalar_value(
        &mut self,
        props: &Props,
        name: &'static str,
        default: f32,
    ) -> Read<(ScalarValue, Option<Loc>)> {
        if let Some((el, loc)) = props.texture(name) {
            return Ok((Textured::Texture(self.texture(el)?), Some(loc)));
        }
        Ok(match props.float(name)? {
            None => (default.into(), None),
            Some((v, loc)) => (v.into(), Some(loc)),
        })
    }
}

/// A constant colour's range: reflectances in [0, 1] (as Mitsuba requires of non-emitter RGB
/// values), other quantities at least 0.
fn check_color(c: Rgb, loc: &Loc, name: &str, usage: SpectrumUse) -> Read<()> {
    let ok = match usage {
        SpectrumUse::Reflectance => c.min_element() >= 0.0 && c.max_element() <= 1.0,
        _ => c.min_element() >= 0.0,
    };
    if !ok || !c.is_finite() {
        let rule = match usage {
            SpectrumUse::Reflectance => "lie in [0, 1]",
            _ => "be at least 0",
        };
        return Err(loc.problem(format!(
            "`{name}` must {rule} in every channel, found ({}, {}, {})",
            c.x, c.y, c.z
        )));
    }
    Ok(())
}
