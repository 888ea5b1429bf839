//! Light sources, in physical units, with Mitsuba 3's emitters' parameters and semantics: one
//! file per kind, [`Light`] the closed set.
//!
//! - [`PointLight`] (`point`): radiant intensity in W/sr, flux `4πI`;
//! - [`SpotLight`] (`spot`): a cone from a point, Mitsuba's falloff;
//! - [`AreaLight`] (`area`): a shape emitting radiance (W/(m²·sr)) from its front, a constant
//!   or a texture on the shape's uv; flux `π ∫ L dA`;
//! - [`EnvironmentLight`] (`envmap`): an equirectangular image of the radiance at infinity;
//! - [`ConstantLight`] (`constant`): the same radiance from every direction at infinity;
//! - [`DirectionalLight`] (`directional`): parallel light of a given irradiance (W/m²);
//! - [`ProjectorLight`] (`projector`): an image projected from a point.
//!
//! Lights *at infinity* (environment, constant, directional) have no place in the scene: their
//! flux is what crosses the scene's bounding sphere ([`SceneSphere`], Mitsuba's: `π r²` times
//! `∫ L dω`, or times the irradiance), and their photons enter through a disc of its radius
//! ([`aim::EntryDisc`]). The environment and constant lights are also what a ray that leaves
//! the scene sees ([`Light::radiance_at_infinity`]).
//!
//! Every kind samples itself, in both directions light is followed, as pbrt-v4's and
//! Mitsuba 3's lights do: toward the light from a point ([`Light::sample_li`],
//! [`Light::pdf_li`]; [`LightSample`]) and out of it ([`Light::sample_emission`],
//! [`Light::pdf_emission`]; [`EmissionSample`], with its position and direction densities and
//! delta flags). Aiming photons at the specular objects ([`aim`]) is a strategy of the latter
//! ([`aim::Emission`]): a sampler of directions (or entry points) with its own density,
//! composed with what the light emits.
//!
//! The lights read the scene that holds them — an area light its shape, the lights at infinity
//! the scene's bounds and what may hide an entry point, aiming the specular objects — through
//! [`SceneView`], which names just that and which the scene implements: the scene imports the
//! lights, and the lights never the scene.

pub mod aim;
mod area;
mod constant;
mod directional;
mod emission;
mod environment;
mod li;
mod point;
mod projector;
mod sample;
mod scene_view;
mod spot;

pub use area::AreaLight;
pub use constant::ConstantLight;
pub use directional::DirectionalLight;
pub use emission::emission_for;
pub use environment::{EnvironmentError, EnvironmentLight};
pub use point::PointLight;
pub use projector::{ProjectorLight, resolution as projector_resolution};
pub use sample::{EmissionPdf, EmissionSample, LightPoint, LightSample};
pub use scene_view::{SceneSphere, SceneView};
pub use spot::{SpotLight, SpotTexture};

use crate::color::Rgb;
use crate::geometry::Vec3;

/// Any light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// An isotropic point emitter.
    Point(PointLight),
    /// A cone of light from a point.
    Spot(SpotLight),
    /// An emitting shape.
    Area(AreaLight),
    /// An image of the radiance at infinity.
    Environment(EnvironmentLight),
    /// Uniform radiance from infinity.
    Constant(ConstantLight),
    /// Parallel light from infinitely far away.
    Directional(DirectionalLight),
    /// An image projected from a point.
    Projector(ProjectorLight),
}

impl Light {
    /// The emitting point of a point, spot or projector light; `None` for the others.
    pub fn position(&self) -> Option<Vec3> {
        match self {
            Light::Point(l) => Some(l.position),
            Light::Spot(l) => Some(l.position),
            Light::Projector(l) => Some(l.position),
            Light::Area(_) | Light::Environment(_) | Light::Constant(_) | Light::Directional(_) => {
                None
            }
        }
    }

    /// Whether the light is at infinity (environment, constant, directional).
    pub fn is_infinite(&self) -> bool {
        matches!(
            self,
            Light::Environment(_) | Light::Constant(_) | Light::Directional(_)
        )
    }

    /// Whether a ray that leaves the scene sees this light (environment, constant): the
    /// lights the path tracer weighs against BSDF sampling when a ray escapes.
    pub fn is_seen_at_infinity(&self) -> bool {
        matches!(self, Light::Environment(_) | Light::Constant(_))
    }

    /// The radiance a ray leaving the scene along the unit direction `d` receives from this
    /// light (zero for lights that are not seen at infinity).
    #[inline]
    pub fn radiance_at_infinity(&self, d: Vec3) -> Rgb {
        match self {
            Light::Environment(l) => l.radiance(d),
            Light::Constant(l) => l.radiance,
            _ => Rgb::ZERO,
        }
    }

    /// Emitted flux (W, RGB). For lights at infinity, the flux that crosses the scene's
    /// bounding sphere ([`SceneSphere`]; zero without bounded objects).
    pub fn flux(&self, scene: &impl SceneView) -> Rgb {
        let disc = || SceneSphere::of(scene).map_or(0.0, |s| s.disc_area());
        match self {
            Light::Point(l) => l.flux(),
            Light::Spot(l) => l.flux(),
            Light::Area(l) => l.flux(&scene.objects()[l.object].shape),
            Light::Environment(l) => l.radiance_integral() * disc(),
            Light::Constant(l) => l.radiance_integral() * disc(),
            Light::Directional(l) => l.irradiance * disc(),
            Light::Projector(l) => l.flux(),
        }
    }

    /// The classic point light that shades `point` under the seed's Phong model (Whitted): a
    /// point light itself, a spot as a point light dimmed by its profile; `None` for the
    /// other kinds, which reach the classic model only through their photons.
    pub fn classic_at(&self, point: Vec3) -> Option<std::borrow::Cow<'_, PointLight>> {
        match self {
            Light::Point(l) => Some(std::borrow::Cow::Borrowed(l)),
            Light::Spot(s) => Some(std::borrow::Cow::Owned(s.classic_at(point))),
            Light::Area(_)
            | Light::Environment(_)
            | Light::Constant(_)
            | Light::Directional(_)
            | Light::Projector(_) => None,
        }
    }

    /// Mitsuba's name of the kind (`point`, `envmap`, ...), for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Light::Point(_) => "point",
            Light::Spot(_) => "spot",
            Light::Area(_) => "area",
            Light::Environment(_) => "envmap",
            Light::Constant(_) => "constant",
            Light::Directional(_) => "directional",
            Light::Projector(_) => "projector",
        }
    }
}
