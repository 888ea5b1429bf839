//! `<emitter>`: Mitsuba's point, spot, projector, directional, constant and environment map
//! emitters, and the area emitters nested in shapes (with a constant or textured radiance),
//! each with Mitsuba's parameters and defaults. All but the projector and the area emitters
//! become plugin descriptions that the light's own constructor reads
//! ([`crate::plugin::light::light`], the one the TOML reader calls too).

use super::reader::Reader;
use super::sensor::x_fov;
use super::transform::uniform_scale;
use super::xml::{El, Loc, Props, Read};
use super::{check, plugin_type};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::light::{Light, ProjectorLight, projector_resolution};
use crate::plugin::{self, Kind};
use crate::spectrum::SpectrumUse;
use crate::texture::{Bitmap, ColorValue, Texture, Textured};
use glam::Affine3A;
use std::sync::Arc;

/// Mitsuba's emitter types that caustic reads outside shapes.
const EMITTERS: &[&str] = &[
    "point",
    "spot",
    "projector",
    "directional",
    "constant",
    "envmap",
];

/// Mitsuba's other emitter types, and why they are refused.
const UNSUPPORTED: &[(&str, &str)] = &[
    (
        "area",
        "an area emitter must be nested inside the <shape> that emits",
    ),
    (
        "sunsky",
        "caustic has no sky model (Hosek–Wilkie sky, Preetham-style sun); render the sky into \
         an equirectangular image and light the scene with an \"envmap\", plus a \
         \"directional\" emitter for the sun",
    ),
    (
        "avg_sunsky",
        "caustic has no sky model; light the scene with an \"envmap\" of the sky",
    ),
    (
        "timed_sunsky",
        "caustic has no sky model; light the scene with an \"envmap\" of the sky",
    ),
    (
        "directionalarea",
        "caustic's area lights emit in every direction of their front side; light leaving a \
         shape only along its normal is not supported",
    ),
];

/// An emitted colour, which must be non-negative.
fn non_negative(c: Rgb, name: &str, loc: &Loc) -> Read<Rgb> {
    if c.min_element() < 0.0 {
        return Err(loc.problem(format!(
            "`{name}` must be at least 0 in every channel, found ({}, {}, {})",
            c.x, c.y, c.z
        )));
    }
    Ok(c)
}

/// A textured emission parameter: a non-negative constant (default 1) or a texture, whose
/// texels must be non-negative too.
fn emission_value(reader: &mut Reader, props: &Props, name: &'static str) -> Read<ColorValue> {
    match reader.color_param(props, name, SpectrumUse::Emission)? {
        None => Ok(Textured::Constant(Rgb::ONE)),
        Some((Textured::Constant(c), loc)) => Ok(Textured::Constant(non_negative(c, name, &loc)?)),
        Some((Textured::Texture(t), loc)) => {
            if super::texture::has_mesh_attribute(&t) {
                return Err(loc.problem(format!(
                    "`{name}` is or holds a \"mesh_attribute\": caustic reads mesh attributes on \
                     BSDF parameters only"
                )));
            }
            if texture_min(&t) < 0.0 {
                return Err(loc.problem(format!(
                    "`{name}` must be at least 0 everywhere, and the texture has negative values"
                )));
            }
            Ok(Textured::Texture(t))
        }
    }
}

/// The smallest value a texture takes in any channel.
fn texture_min(t: &Texture) -> f32 {
    match t {
        Texture::Bitmap(b) => bitmap_min(b),
        Texture::Checkerboard(c) => {
            let min = |v: &ColorValue| match v {
                Textured::Constant(c) => c.min_element(),
                Textured::Texture(t) => texture_min(t),
            };
            min(&c.color0).min(min(&c.color1))
        }
        Texture::MeshAttribute(m) => m.mean().min_element().min(0.0),
        Texture::RawConstant(r) => r.value.min_element(),
    }
}

/// The smallest value of any texel's channels.
fn bitmap_min(b: &Bitmap) -> f32 {
    (0..b.height())
        .flat_map(|y| (0..b.width()).map(move |x| (x, y)))
        .map(|(x, y)| b.texel(x, y).min_element())
        .fold(f32::INFINITY, f32::min)
}

/// A non-negative finite `scale` (default 1).
fn scale(props: &Props) -> Read<f32> {
    match props.float("scale")? {
        None => Ok(1.0),
        Some((s, loc)) => check(s, &loc, |s| s >= 0.0, "at least 0"),
    }
}

/// `to_world` (identity if absent) with where it is given.
fn to_world(props: &Props) -> Read<(Affine3A, Loc)> {
    Ok(match props.transform("to_world")? {
        Some((m, loc)) => (m, loc),
        None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
    })
}

/// A `to_world` whose linear part must be a rotation (a light's frame: a scale or shear would
/// distort its directions).
fn rotation_of(m: &Affine3A, loc: &Loc, what: &str) -> Read<glam::Mat3A> {
    match uniform_scale(&m.matrix3) {
        Some(s) if (s - 1.0).abs() <= 1e-4 => Ok(m.matrix3),
        _ => Err(loc.problem(format!(
            "the {what}'s `to_world` must be a rotation and a translation: a scale or shear \
             would distort its directions"
        ))),
    }
}

impl Reader {
    /// `<emitter>` outside shapes.
    pub(super) fn emitter(&mut self, el: El) -> Read<Light> {
        let kind = plugin_type(&el, "emitter", EMITTERS, UNSUPPORTED)?;
        match kind {
            "projector" => self.projector(el),
            _ => self.plugin_light(el, kind),
        }
    }

    /// A light of [`plugin::light::TYPES`]: its description (textures read) handed to the
    /// light's constructor, which the TOML reader calls too. A spot's projected texture must
    /// be an image that is nowhere negative and no mesh attribute (there is no mesh to read it
    /// on).
    fn plugin_light(&mut self, el: El, kind: &str) -> Read<Light> {
        let nested: &[&str] = if kind == "spot" { &["texture"] } else { &[] };
        let props = Props::read(el, nested)?;
        let description = self.description_as(Kind::Light, kind, &props)?;
        let files = |name: &str| el.resolve(name);
        let check_spot_texture = |t: &Arc<Texture>, at: &plugin::Site| {
            if super::texture::has_mesh_attribute(t) {
                return Err(at.problem(
                    "a spot light's `texture` is or holds a \"mesh_attribute\": a spot light \
                     projects an image, and caustic reads mesh attributes on BSDF parameters \
                     only",
                ));
            }
            if texture_min(t) < 0.0 {
                return Err(at.problem(
                    "a spot light's `texture` must be at least 0 everywhere, and this one has \
                     negative values",
                ));
            }
            Ok(())
        };
        let light = plugin::light::light(&description, check_spot_texture, &files)?;
        for (site, message) in description.take_warnings() {
            self.warn(&site.into(), message);
        }
        Ok(light)
    }

    /// `<emitter type="projector">`: `irradiance` (a colour or a texture), `scale`,
    /// `to_world`, and the field of view as a perspective sensor's (`fov` and `fov_axis`, or
    /// `focal_length`), measured on the texture's aspect ratio.
    fn projector(&mut self, el: El) -> Read<Light> {
        let props = Props::read(el, &["texture"])?;
        let irradiance = emission_value(self, &props, "irradiance")?;
        let scale = scale(&props)?;
        let (m, loc) = to_world(&props)?;
        let frame = rotation_of(&m, &loc, "projector")?;
        let (w, h) = projector_resolution(&irradiance);
        let fov = x_fov(
            &el,
            &props.float("fov")?,
            &props.string("focal_length")?,
            &props.string("fov_axis")?,
            w as f64 / h as f64,
        )?;
        props.finish()?;
        Ok(Light::Projector(ProjectorLight::new(
            Vec3::from(m.translation),
            frame,
            irradiance,
            scale,
            fov as f32,
        )))
    }

    /// `<emitter type="area">` inside a shape: its radiance, a constant or a texture on the
    /// shape's uv.
    pub(super) fn area_emitter(&mut self, el: El) -> Read<ColorValue> {
        let inside = "inside a <shape> only an \"area\" emitter is allowed";
        plugin_type(
            &el,
            "emitter",
            &["area"],
            &[
                ("point", inside),
                ("spot", inside),
                ("projector", inside),
                ("constant", inside),
                ("envmap", inside),
                ("directional", inside),
                ("sunsky", inside),
            ],
        )?;
        let props = Props::read(el, &["texture"])?;
        if let Some(p) = props.value("to_world") {
            return Err(p.el.problem(
                "an area emitter takes no `to_world`: it is placed by the shape it is nested in",
            ));
        }
        let radiance = emission_value(self, &props, "radiance")?;
        props.finish()?;
        Ok(radiance)
    }
}
