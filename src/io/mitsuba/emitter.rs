//! `<emitter>`: point and spot lights, and the area emitters nested in shapes.

use super::transform::uniform_scale;
use super::xml::{El, Props, Read};
use super::{Reader, check, plugin_type};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::light::{Light, PointLight, SpotLight};
use glam::Affine3A;

/// An emitted colour (radiance or intensity), which must be non-negative; a `<spectrum>` is
/// converted as Mitsuba converts emitted light.
fn emission(props: &Props, name: &'static str) -> Read<Rgb> {
    match props.color_as(name, crate::spectrum::SpectrumUse::Emission)? {
        // Mitsuba's default for `radiance` and `intensity`.
        None => Ok(Rgb::ONE),
        Some((c, loc)) => {
            if c.min_element() < 0.0 {
                return Err(loc.problem(format!(
                    "`{name}` must be at least 0 in every channel, found ({}, {}, {})",
                    c.x, c.y, c.z
                )));
            }
            Ok(c)
        }
    }
}

impl Reader {
    /// `<emitter>` outside shapes: a point or spot light.
    pub(super) fn emitter(&mut self, el: El) -> Read<Light> {
        let kind = plugin_type(
            &el,
            "emitter",
            &["point", "spot"],
            &[
                (
                    "area",
                    "an area emitter must be nested inside the <shape> that emits",
                ),
                (
                    "constant",
                    "caustic has no environment light (the background is black)",
                ),
                (
                    "envmap",
                    "caustic has no environment light (the background is black)",
                ),
                (
                    "directional",
                    "caustic has no light at infinity; use a distant point or spot light",
                ),
                ("sunsky", "caustic has no environment light"),
                ("projector", "caustic's spot light has no texture"),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let intensity = emission(&props, "intensity")?;
        let light = match kind {
            "point" => {
                let position = match (props.point("position")?, props.transform("to_world")?) {
                    (Some(_), Some((_, loc))) => {
                        return Err(loc.problem(
                            "give the point light's `position` or its `to_world`, not both",
                        ));
                    }
                    (Some((p, _)), None) => p,
                    (None, Some((m, _))) => Vec3::from(m.translation),
                    (None, None) => Vec3::ZERO,
                };
                Light::Point(PointLight {
                    position,
                    intensity,
                    ambient: Rgb::ZERO,
                    diffuse: Rgb::ONE,
                    specular: Rgb::ONE,
                })
            }
            _ => {
                let cutoff = match props.float("cutoff_angle")? {
                    None => 20.0,
                    Some((c, loc)) => check(
                        c,
                        &loc,
                        |c| c > 0.0 && c < 180.0,
                        "strictly between 0 and 180 degrees",
                    )?,
                };
                let beam = match props.float("beam_width")? {
                    None => cutoff * 0.75,
                    Some((b, loc)) => check(
                        b,
                        &loc,
                        |b| (0.0..=cutoff).contains(&b),
                        &format!("between 0 and `cutoff_angle` ({cutoff} degrees)"),
                    )?,
                };
                let (m, loc) = match props.transform("to_world")? {
                    Some((m, loc)) => (m, loc),
                    None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
                };
                if uniform_scale(&m.matrix3).is_none() {
                    return Err(loc.problem(
                        "the spot light's `to_world` must be a rotation, translation and uniform \
                         scale (a shear or unequal scale would distort its cone)",
                    ));
                }
                let dir = Vec3::from(m.matrix3.z_axis).normalize();
                Light::Spot(SpotLight {
                    position: Vec3::from(m.translation),
                    frame: Frame::from_normal(dir),
                    intensity,
                    cutoff: cutoff.to_radians(),
                    beam_width: beam.to_radians(),
                })
            }
        };
        props.finish()?;
        Ok(light)
    }

    /// `<emitter type="area">` inside a shape: its radiance.
    pub(super) fn area_emitter(&mut self, el: El) -> Read<Rgb> {
        let inside = "inside a <shape> only an \"area\" emitter is allowed";
        plugin_type(
            &el,
            "emitter",
            &["area"],
            &[
                ("point", inside),
                ("spot", inside),
                ("constant", inside),
                ("envmap", inside),
                ("directional", inside),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let radiance = emission(&props, "radiance")?;
        props.finish()?;
        Ok(radiance)
    }
}
