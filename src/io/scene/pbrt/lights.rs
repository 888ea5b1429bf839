//! `LightSource` and `AreaLightSource`: pbrt-v4's lights as caustic's, with pbrt's units.
//!
//! Every pbrt-v4 light divides its spectrum by the spectrum's luminance and multiplies by
//! `scale` ([`super::spectra`]: in RGB an `rgb` stays itself); `power` (or `illuminance`) then
//! rescales so that the light emits that much, computed as pbrt computes it — from the
//! spectrum's normalised luminance, so an `rgb` colour's own luminance is not divided out:
//! a point light's intensity is `I · scale · power / 4π`, a spot's `power / (2π (1 − cos θ₁ +
//! (cos θ₁ − cos θ₀) / 2))`, an area light's radiance `L · scale · power / (π A)`.

use super::params::{ColorParam, Params, unknown_type};
use super::spectra;
use super::state::{AreaSpec, Reader};
use super::transform::{apply_point, apply_vector};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::io::scene::suggest::did_you_mean;
use crate::light::{
    ConstantLight, DirectionalLight, EnvironmentLight, Light, PointLight, SpotLight,
};
use crate::plugin::{Read, Site};
use crate::texture::{Bitmap, BitmapOptions};
use std::f32::consts::PI;

/// pbrt-v4's light types caustic reads.
const LIGHTS: &[&str] = &["point", "spot", "distant", "infinite"];

impl AreaSpec {
    /// The radiance on a shape of `area`.
    pub fn radiance(&self, area: f32) -> Rgb {
        match self.power {
            Some(phi) if area > 0.0 => self.radiance * (phi / (PI * area)),
            _ => self.radiance,
        }
    }
}

impl Reader {
    /// The emitted colour parameter `name` (default: the colour space's illuminant, white).
    fn emitted(&self, p: &Params, name: &str) -> Read<Rgb> {
        let Some((c, at)) = p.color(name)? else {
            return Ok(Rgb::ONE);
        };
        let sources = &self.sources;
        spectra::illuminant(&c, &at, |f| sources.spectrum_file(f, &at))
    }

    /// `scale` (default 1), at least 0.
    fn scale(p: &Params) -> Read<f32> {
        p.float_in("scale", 1.0, |s| s >= 0.0, "at least 0")
    }

    /// `power` (or another target named `name`) if given and positive (pbrt ignores the rest).
    fn target(p: &Params, name: &str) -> Read<Option<f32>> {
        Ok(p.float(name)?.map(|v| v.0).filter(|&v| v > 0.0))
    }

    /// The aim of a spot or distant light (`what` names it in the error): `from` (default the
    /// origin) and the unit direction, through `m`, towards `to` (default +z). Read last, after
    /// every other parameter (it ends the list: an unread one is named before coinciding
    /// points).
    fn aim(p: &Params, m: &glam::Mat4, what: &str) -> Read<(Vec3, Vec3)> {
        let from = p.point3("from")?.map_or(Vec3::ZERO, |v| v.0);
        let (to, to_at) = p.point3("to")?.unwrap_or((Vec3::Z, p.missing("to")));
        p.finish()?;
        let direction = apply_vector(m, to - from)
            .try_normalize()
            .ok_or_else(|| to_at.problem(format!("the {what}'s `from` and `to` coincide")))?;
        Ok((from, direction))
    }

    /// `LightSource "type" params`, placed by the current transform.
    pub(super) fn light(&mut self, ty: &str, p: &Params, at: &Site) -> Read<Light> {
        let m = self.state.ctm;
        match ty {
            "point" => {
                p.check_known(&["I", "scale", "power", "from"])?;
                let mut intensity = self.emitted(p, "I")? * Self::scale(p)?;
                if let Some(phi) = Self::target(p, "power")? {
                    intensity *= phi / (4.0 * PI);
                }
                let from = p.point3("from")?.map_or(Vec3::ZERO, |v| v.0);
                p.finish()?;
                Ok(Light::Point(PointLight {
                    position: apply_point(&m, from),
                    intensity,
                    ambient: Rgb::ZERO,
                    diffuse: Rgb::ONE,
                    specular: Rgb::ONE,
                }))
            }
            "spot" => {
                p.check_known(&[
                    "I",
                    "scale",
                    "power",
                    "from",
                    "to",
                    "coneangle",
                    "conedeltaangle",
                ])?;
                let mut intensity = self.emitted(p, "I")? * Self::scale(p)?;
                let cone = p.angle("coneangle", 30.0)?;
                let delta = p.float_in(
                    "conedeltaangle",
                    5.0,
                    |d| (0.0..=cone).contains(&d),
                    "between 0 and `coneangle`",
                )?;
                if let Some(phi) = Self::target(p, "power")? {
                    let (end, start) = (cone.to_radians().cos(), (cone - delta).to_radians().cos());
                    intensity *= phi / (2.0 * PI * ((1.0 - start) + (start - end) / 2.0));
                }
                let (from, dir) = Self::aim(p, &m, "spot")?;
                if delta > 0.0 {
                    self.warn(
                        at,
                        "the spot's falloff is caustic's (Mitsuba's, linear in angle from \
                         `coneangle` − `conedeltaangle` to `coneangle`), not pbrt's smoothstep in \
                         the cosine: the rim of the beam differs slightly",
                    );
                }
                Ok(Light::Spot(SpotLight {
                    position: apply_point(&m, from),
                    frame: Frame::from_normal(dir),
                    intensity,
                    cutoff: cone.to_radians(),
                    beam_width: (cone - delta).to_radians(),
                    texture: None,
                }))
            }
            "distant" => {
                p.check_known(&["L", "scale", "from", "to", "illuminance"])?;
                let mut irradiance = self.emitted(p, "L")? * Self::scale(p)?;
                if let Some(e) = Self::target(p, "illuminance")? {
                    irradiance *= e;
                }
                // The light travels from `from` towards `to`.
                let (_, direction) = Self::aim(p, &m, "light")?;
                Ok(Light::Directional(DirectionalLight {
                    direction,
                    irradiance,
                }))
            }
            "infinite" => {
                p.check_known(&["L", "scale", "filename", "portal", "illuminance"])?;
                if let Some(param) = p.get("portal") {
                    return Err(param.decl.problem("a `portal` is not supported"));
                }
                if let Some((file, f_at)) = p.string("filename")? {
                    let file = file.to_string();
                    return self.image_sky(p, &file, &f_at);
                }
                let mut radiance = match p.color("L")? {
                    Some((ColorParam::Texture(_), l_at)) => {
                        return Err(l_at.problem("an infinite light's `L` is a constant colour"));
                    }
                    Some(_) => self.emitted(p, "L")?,
                    None => Rgb::ONE,
                };
                radiance *= Self::scale(p)?;
                if let Some(e) = Self::target(p, "illuminance")? {
                    // The illuminance of a uniform sky on an upward-facing patch is π L.
                    radiance *= e / PI;
                }
                p.finish()?;
                Ok(Light::Constant(ConstantLight { radiance }))
            }
            "goniometric" | "projection" => Err(at.problem(format!(
                "the light \"{ty}\" is not supported: caustic's lights are {} (and area lights)",
                LIGHTS.join(", ")
            ))),
            other => Err(unknown_type("light", other, LIGHTS, "caustic reads", at)),
        }
    }

    /// An `infinite` light of the equal-area image `file` (given at `at`), resampled to
    /// caustic's equirectangular map in the light's frame ([`super::envmap`]).
    fn image_sky(&mut self, p: &Params, file: &str, at: &Site) -> Read<Light> {
        if let Some((_, l_at)) = p.color("L")? {
            return Err(l_at.problem("give an infinite light's `L` or its `filename`, not both"));
        }
        if let Some((_, e_at)) = p.float("illuminance")? {
            return Err(e_at.problem("`illuminance` with an image is not supported: use `scale`"));
        }
        let scale = Self::scale(p)?;
        p.finish()?;
        let m = glam::Mat3A::from_mat4(self.state.ctm);
        let light_from_world = m.inverse();
        let orthonormal = (m.transpose() * m - glam::Mat3A::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-4);
        if !orthonormal {
            return Err(at.problem(
                "an image-lit sky is placed by a rotation: a scale or shear would distort it",
            ));
        }
        let path = self.sources.resolve(file, at)?;
        let map = Bitmap::from_file(&path, &BitmapOptions::default())
            .map_err(|e| at.problem(format!("cannot read the environment map: {e}")))?;
        if map.width() != map.height() {
            return Err(at.problem(format!(
                "{}: pbrt-v4's environment maps are square equal-area images, this one is {}×{}",
                path.display(),
                map.width(),
                map.height()
            )));
        }
        let env = super::envmap::to_equirectangular(&map, light_from_world)
            .map_err(|e| at.problem(format!("{}: {e}", path.display())))?;
        let light = EnvironmentLight::new(env, scale, glam::Mat3A::IDENTITY, false)
            .map_err(|e| at.problem(format!("{}: {e}", path.display())))?;
        if (0..map.height())
            .flat_map(|y| (0..map.width()).map(move |x| (x, y)))
            .any(|(x, y)| map.texel(x, y).min_element() < 0.0)
        {
            return Err(at.problem(format!("{} holds negative radiance", path.display())));
        }
        Ok(Light::Environment(light))
    }

    /// `AreaLightSource "diffuse" params`: the emission of the shapes that follow.
    pub(super) fn area_light(&mut self, ty: &str, p: &Params, at: &Site) -> Read<AreaSpec> {
        if ty != "diffuse" {
            return Err(at.problem(format!(
                "unknown area light \"{ty}\"{}: pbrt-v4's only area light is \"diffuse\"",
                did_you_mean(ty, ["diffuse"], "\"")
            )));
        }
        p.check_known(&["L", "scale", "twosided", "power", "filename"])?;
        if let Some((_, f_at)) = p.string("filename")? {
            return Err(
                f_at.problem("an image on an area light (`filename`) is not supported: give `L`")
            );
        }
        if let Some((true, t_at)) = p.boolean("twosided")? {
            return Err(t_at.problem(
                "a two-sided area light is not supported: caustic's area lights emit from the \
                 side their normal points to (use ReverseOrientation to choose it)",
            ));
        }
        let radiance = self.emitted(p, "L")? * Self::scale(p)?;
        let power = Self::target(p, "power")?;
        p.finish()?;
        Ok(AreaSpec { radiance, power })
    }
}
