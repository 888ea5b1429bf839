//! The validated, in-memory scene: what every render phase reads.
//!
//! A `Scene` is built once by a loader ([`crate::io`]) that has checked every value, so the
//! render phases never validate again.

use crate::accel::Accel;
use crate::camera::Camera;
use crate::color::Rgb;
use crate::filter::Filter;
use crate::geometry::{Aabb, Hit, Ray};
use crate::light::{Light, SceneView};
use crate::material::Material;
use crate::medium::Medium;

pub use crate::object::Object;

/// Where the camera pass reads the caustic on surfaces that have an illumination map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CausticLookup {
    /// Nearest photons in the kd-tree, everywhere (the seed's method).
    #[default]
    KdTree,
    /// The filtered illumination map on planes that have one, the kd-tree elsewhere.
    IlluminationMap,
}

/// Which camera pass renders the scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// The seed's Whitted ray tracer with the classic Phong model and the seed's caustic
    /// formula.
    #[default]
    Whitted,
    /// Physically based: direct light, Fresnel-weighted specular paths, the caustic map and
    /// (optionally) the global photon map through a final gather; linear radiance out.
    PhotonMapping,
    /// Physically based and consistent: path tracing with next-event estimation and multiple
    /// importance sampling, plus a progressive caustic photon map whose radius shrinks pass
    /// after pass (see [`crate::integrator::progressive`]); independent passes.
    Progressive,
    /// Physically based and consistent: vertex connection and merging — path tracing, light
    /// tracing, bidirectional connections and progressive photon merging, each path weighed
    /// among the [`Techniques`] by multiple importance sampling (see
    /// [`crate::integrator::vcm`]); independent passes.
    Vcm,
}

impl Integrator {
    /// Every integrator with the name scenes and the command line give it: the one table the
    /// TOML reader, `--integrator` and messages read.
    pub const NAMES: &[(&str, Integrator)] = &[
        ("whitted", Integrator::Whitted),
        ("photon-mapping", Integrator::PhotonMapping),
        ("progressive", Integrator::Progressive),
        ("vcm", Integrator::Vcm),
    ];

    /// The name scenes and the command line give it.
    pub fn name(self) -> &'static str {
        (Self::NAMES.iter())
            .find(|(_, i)| *i == self)
            .map_or("whitted", |(name, _)| name)
    }

    /// The integrator of a name in [`Integrator::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        (Self::NAMES.iter())
            .find(|(n, _)| *n == name)
            .map(|&(_, i)| i)
    }
}

/// The sampling techniques of the combined integrator (`"vcm"`): any subset may be switched
/// on (`--techniques`, `[render] techniques`); each path is weighed among those that can
/// sample it, so switching one off changes the noise, never the mean, as long as some
/// technique left on samples every path (light tracing alone, for one, never sees light
/// arriving through glass at the camera).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Techniques {
    /// `pt`: camera paths that hit an emitter (BSDF sampling).
    pub path: bool,
    /// `nee`: next-event estimation, a camera vertex joined to a point sampled on a light.
    pub next_event: bool,
    /// `lt`: light tracing, a light path's vertex joined to the camera (pinhole cameras).
    pub light: bool,
    /// `bpt`: bidirectional connections between a camera vertex and a light path's vertex.
    pub connect: bool,
    /// `vm`: vertex merging, the progressive photon map's density estimate.
    pub merge: bool,
}

impl Default for Techniques {
    fn default() -> Self {
        Self::ALL
    }
}

impl Techniques {
    /// Bit of [`Techniques::path`] in [`Techniques::from_mask`].
    pub const PATH: u8 = 1;
    /// Bit of [`Techniques::next_event`].
    pub const NEXT_EVENT: u8 = 2;
    /// Bit of [`Techniques::light`].
    pub const LIGHT: u8 = 4;
    /// Bit of [`Techniques::connect`].
    pub const CONNECT: u8 = 8;
    /// Bit of [`Techniques::merge`].
    pub const MERGE: u8 = 16;
    /// Every technique.
    pub const ALL: Self = Self {
        path: true,
        next_event: true,
        light: true,
        connect: true,
        merge: true,
    };
    /// The names, as the command line and the scene files spell them, with their bits.
    pub const NAMES: [(&'static str, u8); 5] = [
        ("pt", Self::PATH),
        ("nee", Self::NEXT_EVENT),
        ("lt", Self::LIGHT),
        ("bpt", Self::CONNECT),
        ("vm", Self::MERGE),
    ];

    /// The techniques whose bits are set in `mask`.
    pub const fn from_mask(mask: u8) -> Self {
        Self {
            path: mask & Self::PATH != 0,
            next_event: mask & Self::NEXT_EVENT != 0,
            light: mask & Self::LIGHT != 0,
            connect: mask & Self::CONNECT != 0,
            merge: mask & Self::MERGE != 0,
        }
    }

    /// The bits of the techniques switched on.
    pub fn mask(self) -> u8 {
        let bit = |on: bool, bit: u8| if on { bit } else { 0 };
        bit(self.path, Self::PATH)
            | bit(self.next_event, Self::NEXT_EVENT)
            | bit(self.light, Self::LIGHT)
            | bit(self.connect, Self::CONNECT)
            | bit(self.merge, Self::MERGE)
    }

    /// Parses a comma-separated list of technique names (`pt,nee,lt,bpt,vm`, or `all`);
    /// the error names what was not understood and the names there are.
    pub fn parse(list: &str) -> Result<Self, String> {
        let mut mask = 0u8;
        for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            if name == "all" {
                mask |= Self::ALL.mask();
                continue;
            }
            match Self::NAMES.iter().find(|(n, _)| *n == name) {
                Some((_, bit)) => mask |= bit,
                None => {
                    return Err(format!(
                        "unknown technique `{name}` (the techniques are pt, nee, lt, bpt, vm, or all)"
                    ));
                }
            }
        }
        if mask == 0 {
            return Err(
                "no technique named (the techniques are pt, nee, lt, bpt, vm, or all)".into(),
            );
        }
        Ok(Self::from_mask(mask))
    }

    /// The comma-separated names of the techniques switched on.
    pub fn names(self) -> String {
        let mask = self.mask();
        let names: Vec<&str> = (Self::NAMES.iter())
            .filter(|(_, bit)| mask & bit != 0)
            .map(|(n, _)| *n)
            .collect();
        names.join(",")
    }
}

/// Settings of the two passes.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Samples per pixel (stratified).
    pub samples_per_pixel: u32,
    /// Caustic photons emitted by all lights together, shared in proportion to their flux.
    pub photons: u64,
    /// Whether point and spot lights aim caustic photons at the specular objects (projection
    /// maps) instead of emitting them over the whole sphere.
    pub photon_aiming: bool,
    /// Physically based mode with the global map: photons emitted over all directions for the
    /// global map.
    pub global_photons: u64,
    /// Longest photon path, in surface interactions.
    pub max_photon_bounces: u32,
    /// Deepest recursion of reflected and refracted camera rays.
    pub max_depth: u32,
    /// Photons gathered for one caustic estimate (k of the k-nearest query).
    pub gather_count: usize,
    /// Largest gather radius in world units.
    pub gather_radius: f32,
    /// Factor on the caustic term of the classic model. The seed gives light energies in
    /// unstated units, and its direct Phong terms have no inverse-square falloff while photon
    /// densities do, so only the scene's author can say how the two scales relate.
    pub caustic_scale: f32,
    /// Where the caustic on mapped planes comes from.
    pub caustic_lookup: CausticLookup,
    /// Seed of every random choice.
    pub seed: u64,
    /// The camera pass.
    pub integrator: Integrator,
    /// Physically based mode: whether a global photon map gives indirect diffuse light
    /// through a final gather (otherwise only direct light, caustics and specular paths).
    pub global_map: bool,
    /// Physically based mode: photons gathered for a global-map radiance estimate.
    pub global_gather_count: usize,
    /// Physically based mode: final-gather rays per camera sample at the first diffuse hit.
    pub final_gather_rays: u32,
    /// The pixel reconstruction filter the film weighs samples by.
    pub filter: Filter,
    /// Whether the camera sees emitters directly as black (Mitsuba's `hide_emitters`); they
    /// still light the scene.
    pub hide_emitters: bool,
    /// Only light that reaches the camera after one bounce: emitters seen directly and direct
    /// light on surfaces, seen directly or through specular surfaces (Mitsuba's `direct`
    /// integrator); no caustics, no indirect light.
    pub direct_only: bool,
    /// Whether the scene asked for the second moment of the pixel values as well (Mitsuba's
    /// `moment` integrator), for an extra output layer.
    pub second_moment: bool,
    /// Whether no light reaches the camera (Mitsuba's `max_depth = 0`, paths of no segment, and
    /// its `aov` integrator without a nested one): the image is black while the layers that
    /// describe the first hit are still written. `max_depth` cannot say it, since it counts the
    /// scatterings after the first segment.
    pub no_radiance: bool,
    /// The integrator a foreign scene file asked for (Mitsuba's `type`, such as `path`), when
    /// caustic renders it with its own.
    pub requested_integrator: Option<String>,
    /// Passes a render runs unless told otherwise; `None` for the integrator's default
    /// ([`crate::integrator::default_passes`]: one per sample of `samples_per_pixel` for
    /// the progressive integrator, whose pass takes one sample per pixel; one for the others,
    /// whose pass is a whole render). Pass `i` does not depend on it.
    pub passes: Option<u32>,
    /// Progressive mode: caustic photons emitted per pass; `None` for one per pixel.
    pub photons_per_pass: Option<u64>,
    /// Progressive mode: the first pass's gather radius in world units; `None` to choose it
    /// from the scene (see [`crate::integrator::progressive`]).
    pub initial_radius: Option<f32>,
    /// Progressive mode: α of the radius schedule `r_i² = r_1² · i^(α−1)`, in (0, 1).
    pub radius_alpha: f32,
    /// Path depth from which Russian roulette may end camera paths (Mitsuba's `rr_depth`).
    pub rr_depth: u32,
    /// Render layers to produce beside the image (progressive mode only; `--layers`).
    pub layers: Vec<crate::film::LayerKind>,
    /// The techniques the combined integrator (`"vcm"`) weighs (every one by default).
    pub techniques: Techniques,
    /// Progressive mode: whether caustic paths come from the caustic photon map (otherwise the
    /// path tracer alone renders everything, as Mitsuba's `path` does: no caustics from point
    /// lights, noisy ones from area lights — for validation).
    pub caustic_map: bool,
    /// Spectral rendering (docs/spectral.md): paths and photons carry four wavelengths instead
    /// of RGB, so dispersive indices split light into its colours. The Whitted integrator
    /// only, for now; RGB (`false`) is the default.
    pub spectral: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            samples_per_pixel: 1,
            photons: 1_000_000,
            photon_aiming: true,
            global_photons: 250_000,
            max_photon_bounces: 16,
            max_depth: 8,
            gather_count: 50,
            gather_radius: 1.0,
            caustic_scale: 1.0,
            caustic_lookup: CausticLookup::KdTree,
            seed: 0,
            integrator: Integrator::Whitted,
            global_map: true,
            global_gather_count: 100,
            final_gather_rays: 4,
            filter: Filter::Box,
            hide_emitters: false,
            direct_only: false,
            second_moment: false,
            no_radiance: false,
            requested_integrator: None,
            passes: None,
            photons_per_pass: None,
            initial_radius: None,
            radius_alpha: 2.0 / 3.0,
            rr_depth: 5,
            caustic_map: true,
            spectral: false,
            layers: Vec::new(),
            techniques: Techniques::ALL,
        }
    }
}

/// Everything needed to render one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The viewpoint and image size.
    pub camera: Camera,
    /// Colour of rays that hit nothing.
    pub background: Rgb,
    /// Light sources.
    pub lights: Vec<Light>,
    /// Materials, referenced by index from objects.
    pub materials: Vec<Material>,
    /// The shapes.
    pub objects: Vec<Object>,
    /// The participating media, referenced by index from the objects'
    /// [`Object::media`] and from [`Scene::camera_medium`] (empty: vacuum everywhere).
    pub media: Vec<Medium>,
    /// The medium the camera is in (Mitsuba's sensor `<ref name="exterior">`).
    pub camera_medium: Option<u32>,
    /// Pass settings.
    pub settings: RenderSettings,
    /// The tree over [`Scene::objects`] that [`Scene::intersect`] and [`Scene::occluded`] use,
    /// built on the first query: the objects must not be changed after that (set this field to
    /// `Default::default()` to have it rebuilt). Build scenes with `accel: Default::default()`.
    pub accel: Accel,
}

/// A hit together with the object that was hit.
#[derive(Clone, Copy, Debug)]
pub struct SceneHit<'a> {
    /// Geometry of the hit.
    pub hit: Hit,
    /// Index of the object in [`Scene::objects`].
    pub object_index: usize,
    /// The object.
    pub object: &'a Object,
}

impl SceneHit<'_> {
    /// Texture coordinates and tangents at the hit ([`Shape::surface`](crate::geometry::shape::Shape::surface)).
    #[inline]
    pub fn surface(&self) -> crate::geometry::SurfaceCoords {
        self.object.shape.surface(&self.hit)
    }
}

impl Scene {
    /// Whether the settings can be rendered as asked: spectral mode is built for the Whitted
    /// and the combined (`vcm`) integrators, the latter in scenes without participating media
    /// (the error says so).
    pub fn check_spectral(&self) -> Result<(), String> {
        if !self.settings.spectral {
            return Ok(());
        }
        match self.settings.integrator {
            Integrator::Whitted => Ok(()),
            Integrator::Vcm if !self.has_media() => Ok(()),
            Integrator::Vcm => Err(
                "spectral mode with the vcm integrator does not follow participating media yet \
                 (render this scene without --spectral)"
                    .into(),
            ),
            other => Err(format!(
                "spectral mode is implemented for the whitted and vcm integrators only, not \
                 {} (render with --integrator vcm or whitted, or without --spectral)",
                other.name()
            )),
        }
    }

    /// Asked for spectral mode without naming an integrator, a scene whose integrator is
    /// `progressive` (every Mitsuba scene's, whatever its `<integrator>`) renders with `vcm`,
    /// which has a spectral mode and the same expected image; the note that says so. `None`
    /// where nothing changes (RGB, another integrator, or media, which spectral `vcm` does not
    /// follow yet: `check_spectral` refuses those with its reason).
    pub fn spectral_integrator(&mut self) -> Option<String> {
        let switch = self.settings.spectral
            && self.settings.integrator == Integrator::Progressive
            && !self.has_media();
        switch.then(|| {
            self.settings.integrator = Integrator::Vcm;
            "spectral mode: rendering with the vcm integrator (progressive has no spectral \
             mode; vcm renders the same expected image; --integrator chooses another)"
                .to_string()
        })
    }

    /// The one warning of an RGB render of a scene with indices that vary with wavelength
    /// (other than Mitsuba's named constants): they are taken at 550 nm.
    pub fn dispersion_warning(&self) -> Option<String> {
        if self.settings.spectral {
            return None;
        }
        let count = (self.materials.iter())
            .filter(|m| m.dispersion().is_some_and(|d| d.warns_in_rgb()))
            .count();
        (count > 0).then(|| {
            format!(
                "{count} material(s) have an index of refraction that varies with wavelength; \
                 an RGB render takes it at {} nm (render with --spectral to see the dispersion)",
                crate::spectrum::ior::RGB_WAVELENGTH
            )
        })
    }

    /// The nearest hit along `ray` closer than `t_max`; among hits at the same distance, the
    /// object listed first. Builds the acceleration structure on the first call.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SceneHit<'_>> {
        crate::counters::count_ray();
        let (hit, object_index) =
            self.accel
                .get(&self.objects)
                .intersect(&self.objects, ray, t_max)?;
        Some(SceneHit {
            hit,
            object_index,
            object: &self.objects[object_index],
        })
    }

    /// Whether anything lies along `ray` closer than `t_max` (for shadow rays).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        crate::counters::count_ray();
        self.accel
            .get(&self.objects)
            .occluded(&self.objects, ray, t_max)
    }

    /// Whether light transport must follow media: the scene has a participating medium, or a
    /// `null` surface (whose shadow rays must cross it).
    pub fn has_media(&self) -> bool {
        !self.media.is_empty()
            || self
                .materials
                .iter()
                .any(|m| matches!(m, Material::Null(_)))
    }

    /// The material of an object.
    #[inline]
    pub fn material_of(&self, object: &Object) -> &Material {
        &self.materials[object.material]
    }

    /// Bounds of every bounded object (planes excluded).
    pub fn bounds(&self) -> Aabb {
        crate::object::bounds_of(&self.objects)
    }
}

/// What the lights read of the scene, the scene's own.
impl SceneView for Scene {
    #[inline]
    fn objects(&self) -> &[Object] {
        &self.objects
    }

    #[inline]
    fn material_of(&self, object: &Object) -> &Material {
        Scene::material_of(self, object)
    }

    #[inline]
    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        Scene::occluded(self, ray, t_max)
    }
}
