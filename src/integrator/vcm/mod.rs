//! The combined integrator (`"vcm"`): vertex connection and merging (Georgiev et al. 2012,
//! "Light transport simulation with vertex connection and merging"; Hachisuka et al. 2012, "A
//! path space extension for robust light transport simulation"), in independent passes.
//!
//! # The techniques
//!
//! Pass `i` traces one **light path** per pixel from the lights (a light chosen by flux; its
//! own emission or, with equal probability where the scene has one, the caustic photons' aimed
//! emission, `vcm/lights.rs`), then one **camera path** per pixel. Every light path with `n`
//! vertices can be made by several techniques ([`crate::scene::Techniques`]):
//! - `pt`: the camera path hits an emitter (or leaves the scene towards a light at infinity);
//! - `nee`: a camera vertex joined to a point sampled on a light (next-event estimation);
//! - `lt`: a light path's vertex joined to the camera (light tracing), splatted into the pixels
//!   the point projects onto — the unbiased technique for caustics the camera sees directly;
//! - `bpt`: a camera vertex joined to a vertex of its pixel's light path;
//! - `vm`: a camera vertex merged with every light vertex of the pass within the radius `r_i`
//!   (a density estimate, as the progressive photon map's), the one technique that finds paths
//!   such as light → glass → floor → glass → camera from a point light.
//!
//! Each contribution is weighed by the power heuristic over all techniques switched on that
//! could have made the same path ([`mis`]), so every path is counted once, mostly by the
//! technique that samples it best. Merging's density is that of a connection times `π r² N`
//! (`N` light paths), so it gives way to the connections where they are good (diffuse
//! interreflection, caustics seen directly) and takes over where they are not (caustics seen
//! through glass, tiny light sources in glossy reflectors).
//!
//! # Radius and passes
//!
//! The radius schedule is the progressive integrator's, `r_i² = r_1² · i^(α−1)` (Knaus and
//! Zwicker 2011), with its automatic first radius ([`crate::integrator::progressive`]): the
//! merged part of the image is consistent, the rest of it unbiased. A pass depends on the
//! scene, its seed and `i` only: light paths are traced in fixed chunks and their splats
//! applied in path order, so the image is the same on any number of threads.
//!
//! # Where it applies
//!
//! Every light, BSDF and texture of the other physically based integrators, `max_depth`,
//! `rr_depth` and `hide_emitters`. Light tracing needs a pinhole camera: with a thin lens or an
//! orthographic camera it is left out of the weights (and of the render). The render layers
//! are the progressive integrator's; `caustic` holds every caustic path (light → delta
//! surfaces → a density-lobe surface → …), whichever technique found it.

pub mod band;
mod camera_path;
mod grid;
mod light_path;
mod lights;
mod medium_photons;
mod medium_walk;
pub mod mis;
mod passes;
mod walks;

pub use light_path::light_path_bytes;
pub use passes::{VcmPasses, render};

use crate::camera::CameraRays;
use crate::color::Rgb;
use crate::filter::FilterSampler;
use crate::integrator::progressive::{PathSample, Progressive, Stage, pass_radius};
use crate::light::Light;
use crate::photon::trace::shading_correction;
use crate::scene::{Scene, Techniques};
use lights::Emitters;

/// Random-stream domain of the light paths.
const DOMAIN_LIGHT: u64 = 13;

/// Random-stream domain of the camera paths.
const DOMAIN_CAMERA: u64 = 14;

/// The combined integrator for one scene: what stays the same from pass to pass.
pub struct Vcm<'a> {
    scene: &'a Scene,
    emitters: Emitters,
    rays: CameraRays,
    filter: FilterSampler,
    /// The techniques in use (light tracing off where the camera cannot be connected to).
    techniques: Techniques,
    initial_radius: f32,
    alpha: f32,
    /// Light paths per pass.
    light_paths: u64,
    /// `π r²` of the pass being rendered (set by [`Vcm::begin_pass`]).
    merge_area: f64,
    /// `r²` of the pass being rendered.
    merge_radius2: f32,
    /// `4/3 π r_v³` of the pass being rendered: the volume photons' ball
    /// (`vcm/medium_photons.rs`).
    merge_volume: f64,
    /// `r_v²` of the pass being rendered.
    volume_radius2: f32,
    /// The first pass's volume radius (`vcm/medium_photons.rs`).
    initial_volume_radius: f32,
    /// The medium each light sends its light into (scenes with media only).
    light_media: Vec<Option<u32>>,
    /// Which lights send photons in a scene with media: the delta ones
    /// (`vcm/medium_photons.rs`).
    photon_lights: Vec<bool>,
    /// The longest path, in segments.
    max_segments: u32,
    hide_emitters: bool,
    /// The lights a ray that leaves the scene sees (environment, constant).
    seen_at_infinity: Vec<usize>,
    /// Whether camera paths follow media (`vcm/medium_walk.rs`): the scene has media or null
    /// surfaces.
    volumetric: bool,
}

impl<'a> Vcm<'a> {
    /// Prepares the passes of `scene`: its lights and the first radius.
    pub fn new(scene: &'a Scene) -> Self {
        let settings = &scene.settings;
        let rays = scene.camera.rays();
        let techniques = Self::techniques_of(scene);
        let max_segments = Self::max_segments_of(scene);
        let emitters = Emitters::new(scene);
        let light_paths = Self::light_path_count(scene, &emitters, &techniques);
        // The progressive integrator's first radius, from a pilot batch of caustic photons,
        // unless the scene sets one (or nothing merges).
        let initial_radius = match settings.initial_radius {
            Some(r) => r,
            None if techniques.merge && light_paths > 0 => Progressive::new(scene).initial_radius(),
            None => 1.0,
        };
        let mut vcm = Self {
            scene,
            emitters,
            rays,
            filter: FilterSampler::new(settings.filter),
            techniques,
            initial_radius,
            alpha: settings.radius_alpha,
            light_paths,
            merge_area: 0.0,
            merge_radius2: 0.0,
            merge_volume: 0.0,
            volume_radius2: 0.0,
            initial_volume_radius: initial_radius,
            light_media: Vec::new(),
            photon_lights: scene.lights.iter().map(|l| !is_hittable_light(l)).collect(),
            max_segments,
            hide_emitters: settings.hide_emitters,
            seen_at_infinity: (scene.lights.iter().enumerate())
                .filter(|(_, l)| l.is_seen_at_infinity())
                .map(|(k, _)| k)
                .collect(),
            volumetric: scene.has_media(),
        };
        if vcm.volumetric {
            vcm.light_media = vcm.media_of_lights();
        }
        if vcm.volumetric && vcm.techniques.merge && vcm.light_paths > 0 {
            vcm.initial_volume_radius = vcm.pilot_volume_radius();
        }
        vcm
    }

    /// The techniques a render of `scene` uses: its settings', light tracing left out where
    /// the camera cannot be connected to.
    fn techniques_of(scene: &Scene) -> Techniques {
        let mut techniques = scene.settings.techniques;
        techniques.light &= scene.camera.rays().is_pinhole();
        if scene.has_media() {
            // In media, light paths serve merging alone (`vcm/medium_photons.rs`): camera
            // paths follow media (`vcm/medium_walk.rs`) and merge where they scatter.
            techniques.light = false;
            techniques.connect = false;
        }
        techniques
    }

    /// The longest path of `scene`, in segments (Mitsuba's `max_depth` counts them; caustic's
    /// counts scatterings, one less).
    fn max_segments_of(scene: &Scene) -> u32 {
        let settings = &scene.settings;
        if settings.no_radiance {
            0
        } else {
            (settings.max_depth.saturating_add(1)).min(mis::MAX_VERTICES as u32 - 2)
        }
    }

    /// Light paths a pass traces (see [`light_paths_per_pass`]).
    fn light_path_count(scene: &Scene, emitters: &Emitters, techniques: &Techniques) -> u64 {
        // Light paths only serve light tracing, connections and merging.
        let uses_light_paths = techniques.light || techniques.connect || techniques.merge;
        if !emitters.any() || Self::max_segments_of(scene) == 0 || !uses_light_paths {
            return 0;
        }
        if scene.has_media() && scene.lights.iter().all(is_hittable_light) {
            // In media, light paths leave the delta lights only (`vcm/medium_photons.rs`).
            return 0;
        }
        let pixels = u64::from(scene.camera.width) * u64::from(scene.camera.height);
        scene.settings.photons_per_pass.unwrap_or(pixels).max(1)
    }

    /// The merging radius of pass `pass` (0-based).
    pub fn radius(&self, pass: u32) -> f32 {
        pass_radius(self.initial_radius, self.alpha, pass)
    }

    /// The first pass's radius.
    pub fn initial_radius(&self) -> f32 {
        self.initial_radius
    }

    /// The techniques this scene's passes use.
    pub fn techniques(&self) -> Techniques {
        self.techniques
    }

    /// Sets what the weights of pass `pass` need (its merging radius).
    fn begin_pass(&mut self, pass: u32) -> f32 {
        let r = self.radius(pass);
        self.merge_area = std::f64::consts::PI * f64::from(r) * f64::from(r);
        self.merge_radius2 = r * r;
        let rv = f64::from(self.volume_radius(pass));
        self.merge_volume = 4.0 / 3.0 * std::f64::consts::PI * rv * rv * rv;
        self.volume_radius2 = (rv * rv) as f32;
        r
    }
}

/// The render component a light-tracing splat belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    /// The light's first surface, seen directly.
    Direct,
    /// Light that reached the surface the camera sees after other surfaces.
    Indirect,
    /// A caustic path.
    Caustic,
}

/// Adds light found at a camera vertex of stage `stage` to its component: a caustic path's
/// to `caustic`; light that reached the first density-lobe surface straight from a light
/// (`!bounced`) to `direct`, or `specular` when the camera sees that surface through delta
/// ones; everything else to `indirect`.
#[inline]
fn add(out: &mut PathSample, stage: Stage, caustic: bool, bounced: bool, value: Rgb) {
    if caustic {
        out.caustic += value;
        return;
    }
    match stage {
        Stage::Specular { .. } => out.emission += value,
        Stage::Stored {
            first: true,
            seen_through: false,
        } if !bounced => out.direct += value,
        Stage::Stored {
            first: true,
            seen_through: true,
        } if !bounced => out.specular += value,
        _ => out.indirect += value,
    }
}

/// Light paths a pass of `scene` traces: its `photons_per_pass`, else one a pixel; none when
/// no technique uses them or no light emits.
pub fn light_paths_per_pass(scene: &Scene) -> u64 {
    Vcm::light_path_count(scene, &Emitters::new(scene), &Vcm::techniques_of(scene))
}

/// Whether a light can be hit by a camera path (area lights, lights seen at infinity): the
/// others are Diracs that only next-event estimation samples.
#[inline]
fn is_hittable_light(light: &Light) -> bool {
    matches!(light, Light::Area(_)) || light.is_seen_at_infinity()
}

/// Whether `x` is a positive number (false for zero, negatives and NaN): the test every
/// contribution passes before it costs a shadow ray.
#[inline]
fn positive(x: f32) -> bool {
    x > 0.0
}
