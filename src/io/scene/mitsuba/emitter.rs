//! `<emitter>`: Mitsuba's point, spot, projector, directional, constant and environment map
//! emitters, and the area emitters nested in shapes (with a constant or textured radiance).
//! Each becomes a plugin description that the light's own constructor reads
//! ([`crate::plugin::light::light`], [`crate::plugin::light::area`]: the ones the TOML reader
//! calls too); the reader here only checks the type and reads the textures.

use super::plugin_type;
use super::reader::Reader;
use super::xml::{El, Props, Read};
use crate::light::Light;
use crate::plugin::{self, Kind};
use crate::texture::ColorValue;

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

impl Reader {
    /// `<emitter>` outside shapes: its description (textures read) handed to the light's
    /// constructor, which the TOML reader calls too.
    pub(super) fn emitter(&mut self, el: El) -> Read<Light> {
        let types: Vec<&str> = plugin::light::types().collect();
        let kind = plugin_type(&el, "emitter", &types, UNSUPPORTED)?;
        let nested: &[&str] = if matches!(kind, "spot" | "projector") {
            &["texture"]
        } else {
            &[]
        };
        let props = Props::read(el, nested)?;
        let description = self.description_as(Kind::Light, kind, &props)?;
        let light = plugin::light::light(&description, &|name| el.resolve(name))?;
        self.take_warnings(&description);
        Ok(light)
    }

    /// `<emitter type="area">` inside a shape: its radiance, a constant or a texture on the
    /// shape's uv, read by the area emitter's constructor (the TOML reader's too).
    pub(super) fn area_emitter(&mut self, el: El) -> Read<ColorValue> {
        let inside = "inside a <shape> only an \"area\" emitter is allowed";
        let elsewhere: Vec<(&str, &str)> = plugin::light::types()
            .chain(["sunsky"])
            .map(|kind| (kind, inside))
            .collect();
        plugin_type(&el, "emitter", &["area"], &elsewhere)?;
        let props = Props::read(el, &["texture"])?;
        let description = self.description_as(Kind::Light, "area", &props)?;
        let radiance = plugin::light::area(&description, &|name| el.resolve(name))?;
        self.take_warnings(&description);
        Ok(radiance)
    }
}
