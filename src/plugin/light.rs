//! The light plugins by name: each type's parameter table (`src/light/NAME.md`) and the one
//! constructor from a description to a [`Light`] that both scene formats call (Mitsuba's
//! `<emitter>`, TOML's `[[lights]]`).
//!
//! The formats place a light differently — TOML by `position`, `look_at` and `direction`,
//! Mitsuba by a `to_world` transform (or `position`/`direction`) — and TOML's point light
//! keeps the seed's `energy` and classic colours: the tables say which format reads which.
//! The projector and the area emitters nested in Mitsuba shapes are still read by each
//! reader's own code.

use super::texture::Files;
use super::{ByFormat, Format, Formats, Kind, Properties, Read, Site, Value};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::light::{
    ConstantLight, DirectionalLight, EnvironmentLight, Light, PointLight, SpotLight, SpotTexture,
};
use crate::spectrum::SpectrumUse;
use crate::texture::{Bitmap, BitmapOptions, Texture};
use glam::Affine3A;
use std::sync::Arc;

/// The parameters of `point`.
#[doc = include_str!("../light/point.md")]
pub const POINT: &str = include_str!("../light/point.md");
/// The parameters of `spot`.
#[doc = include_str!("../light/spot.md")]
pub const SPOT: &str = include_str!("../light/spot.md");
/// The parameters of `directional`.
#[doc = include_str!("../light/directional.md")]
pub const DIRECTIONAL: &str = include_str!("../light/directional.md");
/// The parameters of `constant`.
#[doc = include_str!("../light/constant.md")]
pub const CONSTANT: &str = include_str!("../light/constant.md");
/// The parameters of `envmap`.
#[doc = include_str!("../light/envmap.md")]
pub const ENVMAP: &str = include_str!("../light/envmap.md");

/// The light types this constructor builds, in the order messages list them, each with its
/// parameter table ([`super::parameters`]) and the formats that read it.
pub const TYPES: &[(&str, &str, Formats)] = &[
    ("point", POINT, Formats::Both),
    ("spot", SPOT, Formats::Both),
    ("directional", DIRECTIONAL, Formats::Both),
    ("constant", CONSTANT, Formats::Both),
    ("envmap", ENVMAP, Formats::Both),
];

/// The parameter table of light type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    TYPES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, t, _)| t)
}

/// The light a description gives: its parameters checked against its type's table, read,
/// and any left unread an error. A Mitsuba spot's projected texture is the front-end's to
/// check (an image, nowhere negative, no mesh attribute): `spot_texture` does; files (an
/// environment map's image) are found by `files`.
///
/// # Panics
/// If the description's type is not one of [`TYPES`]: the front-end checks that first.
pub fn light(
    p: &Properties,
    spot_texture: impl FnOnce(&Arc<Texture>, &Site) -> Read<()>,
    files: Files,
) -> Read<Light> {
    let table =
        parameters(&p.type_name).unwrap_or_else(|| panic!("{:?} is not a light", p.type_name));
    debug_assert_eq!(p.kind, Kind::Light);
    if p.type_name == "envmap" {
        // Mitsuba's `bitmap` and `data` give texels from Python or C++: no scene file can.
        for runtime in ["bitmap", "data"] {
            if let Some(q) = p.get(runtime) {
                return Err(q.element.problem(format!(
                    "`{runtime}` gives an environment map its texels from Python or C++ at run \
                     time; in a scene file give `filename`"
                )));
            }
        }
    }
    p.check_known(table)?;
    let light = match p.type_name.as_str() {
        "point" => point(p)?,
        "spot" => spot(p, spot_texture)?,
        "directional" => directional(p)?,
        "envmap" => envmap(p, files)?,
        _ => Light::Constant(ConstantLight {
            radiance: emission(p, "radiance", Rgb::ONE)?,
        }),
    };
    p.finish()?;
    Ok(light)
}

/// An emitted colour (radiance, intensity, irradiance): at least 0 in every channel,
/// `default` if left out.
fn emission(p: &Properties, name: &str, default: Rgb) -> Read<Rgb> {
    Ok(match p.color_given(name, SpectrumUse::Emission)? {
        None => default,
        Some((crate::texture::Textured::Constant(c), _)) => c,
        Some((_, at)) => {
            return Err(at.problem(format!(
                "`{name}` of {} takes a colour, not a texture",
                p.owner
            )));
        }
    })
}

/// A point or direction: Mitsuba's `<point>`/`<vector>`, TOML's `[x, y, z]`; with where it
/// is given.
fn vector(p: &Properties, name: &str) -> Read<Option<(Vec3, Site)>> {
    let Some(q) = p.get(name) else {
        return Ok(None);
    };
    match &q.value {
        Value::Vector(v) => Ok(Some((*v, q.at.clone()))),
        Value::Rgb(c, _) => Ok(Some((*c, q.at.clone()))),
        _ => Err(p.wrong(
            q,
            ByFormat::new("a <point>", "[x, y, z], an array of 3 numbers"),
        )),
    }
}

/// A vector TOML requires: an error at the light where it is left out.
fn required_vector(p: &Properties, name: &str) -> Read<(Vec3, Site)> {
    vector(p, name)?.ok_or_else(|| {
        p.missing("point", name).problem(format!(
            "missing field `{name}`; expected [x, y, z], an array of 3 numbers"
        ))
    })
}

/// `to_world`, if given, with where it is.
fn to_world(p: &Properties) -> Read<Option<(Affine3A, Site)>> {
    let Some(q) = p.get("to_world") else {
        return Ok(None);
    };
    match &q.value {
        Value::Transform(m) => Ok(Some((*m, q.element.clone()))),
        _ => Err(p.wrong(q, ByFormat::new("a <transform>", "a transform"))),
    }
}

/// `point`: Mitsuba's radiant `intensity` at `position` or `to_world`'s origin; TOML's seed
/// light, its flux as `energy` (intensity = energy · colour / 4π) or its `intensity`, with the
/// classic model's colours.
fn point(p: &Properties) -> Read<Light> {
    if p.format == Format::Mitsuba {
        let intensity = emission(p, "intensity", Rgb::ONE)?;
        let position = match (vector(p, "position")?, to_world(p)?) {
            (Some(_), Some((_, at))) => {
                return Err(
                    at.problem("give the point light's `position` or its `to_world`, not both")
                );
            }
            (Some((v, _)), None) => v,
            (None, Some((m, _))) => Vec3::from(m.translation),
            (None, None) => Vec3::ZERO,
        };
        return Ok(Light::Point(PointLight {
            position,
            intensity,
            ambient: Rgb::ZERO,
            diffuse: Rgb::ONE,
            specular: Rgb::ONE,
        }));
    }
    let (position, _) = required_vector(p, "position")?;
    let color = emission(p, "color", Rgb::ONE)?;
    let intensity = match (p.has("energy"), p.has("intensity")) {
        (true, true) => {
            let q = p.get("intensity").expect("given");
            return Err(q.element.problem(
                "give either `energy` (the seed's flux) or `intensity` (W/sr), not both",
            ));
        }
        (false, true) => emission(p, "intensity", Rgb::ZERO)? * color,
        (_, false) => {
            let Some((energy, at)) = p.number("energy")? else {
                return Err(p.missing("float", "energy").problem(
                    "missing field `energy`; expected a number (the seed's flux), or \
                     `intensity` in W/sr",
                ));
            };
            let energy = super::check(energy, &at, |e| e >= 0.0, "at least 0")?;
            color * (energy / (4.0 * std::f32::consts::PI))
        }
    };
    Ok(Light::Point(PointLight {
        position,
        intensity,
        ambient: emission(p, "ambient", Rgb::ZERO)?,
        diffuse: emission(p, "diffuse", Rgb::ONE)?,
        specular: emission(p, "specular", Rgb::ONE)?,
    }))
}

/// `directional`: `irradiance` travelling along `direction` (Mitsuba: or `to_world`'s +z,
/// not both; its default +z).
fn directional(p: &Properties) -> Read<Light> {
    let irradiance = emission(p, "irradiance", Rgb::ONE)?;
    let direction = match (p.format, vector(p, "direction")?, to_world(p)?) {
        (_, Some(_), Some((_, at))) => {
            return Err(
                at.problem("give the directional light's `direction` or its `to_world`, not both")
            );
        }
        (Format::Mitsuba, Some((d, at)), None) => d
            .try_normalize()
            .ok_or_else(|| at.problem("`direction` must not be the zero vector"))?,
        (Format::Toml, Some((d, at)), None) => d.try_normalize().ok_or_else(|| {
            at.problem("must be a non-zero direction (the way the light travels)")
        })?,
        (_, None, Some((m, at))) => Vec3::from(m.matrix3.z_axis)
            .try_normalize()
            .ok_or_else(|| at.problem("`to_world` maps +z to nothing"))?,
        (Format::Toml, None, None) => required_vector(p, "direction")?.0,
        // Mitsuba's default: along +z.
        (Format::Mitsuba, None, None) => Vec3::Z,
    };
    Ok(Light::Directional(DirectionalLight {
        direction,
        irradiance,
    }))
}

/// `spot`: `intensity` in a cone of `cutoff_angle` with a full beam of `beam_width`
/// (degrees), at `position` aimed at `look_at` (TOML) or at `to_world`'s origin along its +z
/// (Mitsuba, with an optional projected `texture`, which `check_texture` checks).
fn spot(
    p: &Properties,
    check_texture: impl FnOnce(&Arc<Texture>, &Site) -> Read<()>,
) -> Read<Light> {
    let (position, axis) = if p.format == Format::Toml {
        let (position, _) = required_vector(p, "position")?;
        let (target, at) = required_vector(p, "look_at")?;
        let Some(axis) = (target - position).try_normalize() else {
            return Err(at.problem("must differ from `position`: the spot would point nowhere"));
        };
        (position, axis)
    } else {
        (Vec3::ZERO, Vec3::Z)
    };
    let intensity = emission(p, "intensity", Rgb::ONE)?;
    let texture = match p.texture("texture") {
        Ok(t) => t,
        Err(_) => {
            let q = p.get("texture").expect("given");
            return Err(q.at.problem(
                "a spot light's `texture` must be a <texture> (an image); a constant colour \
                 belongs in `intensity`",
            ));
        }
    };
    if let Some((t, at)) = &texture {
        check_texture(t, at)?;
    }
    let (cutoff_ok, cutoff_rule): (fn(f32) -> bool, _) = match p.format {
        Format::Toml => (
            |a| a > 0.0 && a <= 180.0,
            "between 0 (excluded) and 180 degrees",
        ),
        Format::Mitsuba => (
            |a| a > 0.0 && a < 180.0,
            "strictly between 0 and 180 degrees",
        ),
    };
    let (cutoff, _) = p.number_in("cutoff_angle", 20.0, cutoff_ok, cutoff_rule)?;
    let (beam, _) = match p.format {
        Format::Toml => p.number_in(
            "beam_width",
            cutoff * 0.75,
            |b| b > 0.0 && b <= cutoff,
            "greater than 0 and at most cutoff_angle",
        )?,
        Format::Mitsuba => p.number_in(
            "beam_width",
            cutoff * 0.75,
            |b| (0.0..=cutoff).contains(&b),
            &format!("between 0 and `cutoff_angle` ({cutoff} degrees)"),
        )?,
    };
    let mut light = SpotLight {
        position,
        frame: Frame::from_normal(axis),
        intensity,
        cutoff: cutoff.to_radians(),
        beam_width: beam.to_radians(),
        texture: None,
    };
    if p.format == Format::Mitsuba {
        let (m, at) = to_world(p)?
            .unwrap_or_else(|| (Affine3A::IDENTITY, p.missing("transform", "to_world")));
        if super::transform::uniform_scale(&m.matrix3).is_none() {
            return Err(at.problem(
                "the spot light's `to_world` must be a rotation, translation and uniform scale \
                 (a shear or unequal scale would distort its cone)",
            ));
        }
        light.position = Vec3::from(m.translation);
        light.frame = Frame::from_normal(Vec3::from(m.matrix3.z_axis).normalize());
        // The texture is laid across the beam by the spot's own local x and y.
        light.texture = texture.map(|(texture, _)| SpotTexture {
            texture,
            x: Vec3::from(m.matrix3.x_axis).normalize(),
            y: Vec3::from(m.matrix3.y_axis).normalize(),
        });
    }
    Ok(Light::Spot(light))
}

/// `envmap`: an equirectangular image (Mitsuba's `filename`, TOML's `file`, found by
/// `files`), decoded as Mitsuba decodes a `bitmap` (8- and 16-bit images from sRGB, EXR and
/// HDR as they are) and nowhere negative, times `scale`, turned by `to_world` (Mitsuba: a
/// rotation) or `rotate` (TOML: Euler angles in degrees, applied z, y, x).
fn envmap(p: &Properties, files: Files) -> Read<Light> {
    let file = p.by_format(ByFormat::new("filename", "file"));
    let Some((name, at)) = p.string(file)? else {
        return Err(match p.format {
            Format::Mitsuba => p.site.problem(
                "an \"envmap\" needs its image: <string name=\"filename\" value=\"...\"/> (an \
                 equirectangular map, e.g. an .exr or .hdr file)",
            ),
            Format::Toml => p.missing("string", "file").problem(
                "missing field `file`; expected the path of an image file (.exr, .hdr, .png, .jpg)",
            ),
        });
    };
    let path = files(name).map_err(|m| at.problem(format!("cannot find the file: {m}")))?;
    let (scale, _) = p.number_in("scale", 1.0, |s| s >= 0.0, "at least 0")?;
    let rotation = match p.format {
        Format::Toml => {
            let r = vector(p, "rotate")?.map_or(Vec3::ZERO, |(v, _)| v);
            let r = r * (std::f32::consts::PI / 180.0);
            glam::Mat3A::from_quat(glam::Quat::from_euler(glam::EulerRot::ZYX, r.z, r.y, r.x))
        }
        Format::Mitsuba => {
            let (m, at) = to_world(p)?
                .unwrap_or_else(|| (Affine3A::IDENTITY, p.missing("transform", "to_world")));
            match super::transform::uniform_scale(&m.matrix3) {
                Some(s) if (s - 1.0).abs() <= 1e-4 => m.matrix3,
                _ => {
                    return Err(at.problem(
                        "the environment map's `to_world` must be a rotation and a translation: \
                         a scale or shear would distort its directions",
                    ));
                }
            }
        }
    };
    let mis_compensation = p.boolean("mis_compensation", false)?;
    let bitmap = Bitmap::from_file(&path, &BitmapOptions::default())
        .map_err(|e| at.problem(format!("cannot read the environment map: {e}")))?;
    let min = (0..bitmap.height())
        .flat_map(|y| (0..bitmap.width()).map(move |x| (x, y)))
        .map(|(x, y)| bitmap.texel(x, y).min_element())
        .fold(f32::INFINITY, f32::min);
    if min.is_nan() || min < 0.0 {
        return Err(at.problem(format!(
            "the environment map {} holds negative radiance ({min}); light is not negative",
            path.display()
        )));
    }
    EnvironmentLight::new(bitmap, scale, rotation, mis_compensation)
        .map(Light::Environment)
        .map_err(|e| at.problem(format!("{}: {e}", path.display())))
}
