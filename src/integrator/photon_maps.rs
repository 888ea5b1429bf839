//! The photon phase of the integrators whose pass is a whole render (`whitted`,
//! `photon_mapping`): trace the pass's photons, splat the caustic ones into the illumination
//! maps of the planes that ask for one, and build the kd-trees the camera pass gathers from.

use super::passes::{PassImage, PhaseTimes, RenderStats};
use crate::geometry::Aabb;
use crate::geometry::shape::Shape;
use crate::light::Light;
use crate::photon::illumination::IlluminationMap;
use crate::photon::map::PhotonMap;
use crate::photon::trace::trace_stored;
use crate::progress::Progress;
use crate::scene::Scene;
use std::time::Instant;

/// The photon maps of one pass, with their counts and timings.
pub struct PhotonMaps {
    /// The caustic map.
    pub caustic: PhotonMap,
    /// The global map, if the integrator asked for one.
    pub global: Option<PhotonMap>,
    /// The illumination map of every plane that asks for one (indexed like the objects).
    pub illumination: Vec<Option<IlluminationMap>>,
    /// Photons emitted by all lights.
    pub emitted: u64,
    /// Photons stored in the caustic map.
    pub stored: u64,
    /// Photons stored in the global map.
    pub global_stored: u64,
    /// Tracing the photons, in milliseconds.
    pub photon_tracing_ms: f64,
    /// Building the illumination maps and kd-trees, in milliseconds.
    pub tree_build_ms: f64,
}

/// Milliseconds since `since`.
pub(super) fn millis(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

impl PhotonMaps {
    /// Traces the scene's photons (its caustic photons; with `global_map` its global photons
    /// too) and builds the maps.
    pub fn trace(scene: &Scene, progress: &Progress, global_map: bool) -> Self {
        let start = Instant::now();
        let settings = &scene.settings;
        let global_photons = if global_map {
            settings.global_photons
        } else {
            0
        };
        let bar = progress.phase("photons", settings.photons + global_photons);
        let mut pass = trace_stored(scene, settings.photons, &|n| bar.inc(n));
        bar.finish_and_clear();
        let photon_tracing_ms = millis(start);

        let build_start = Instant::now();
        let caustic = &pass.caustic;
        let illumination =
            build_illumination_maps(scene, caustic.iter().zip(caustic.objects().iter().copied()));
        pass.caustic.drop_objects();
        let stored = pass.caustic.len() as u64;
        let global_stored = pass.global.len() as u64;
        let (map, global) = rayon::join(
            || PhotonMap::from_stored(pass.caustic),
            || global_map.then(|| PhotonMap::from_stored(pass.global)),
        );
        Self {
            caustic: map,
            global,
            illumination,
            emitted: pass.emitted,
            stored,
            global_stored,
            photon_tracing_ms,
            tree_build_ms: millis(build_start),
        }
    }

    /// The pass of a whole render: its image, rendered by a camera pass of `camera_pass_ms`
    /// that traced `camera_rays`, and the figures of the render that began at `start`.
    pub fn pass_image(
        &self,
        scene: &Scene,
        (image, camera_rays): (crate::film::Image, u64),
        camera_pass_ms: f64,
        start: Instant,
    ) -> PassImage {
        let settings = &scene.settings;
        PassImage {
            image,
            layers: Vec::new(),
            radius: Some(settings.gather_radius),
            radius_contrast: None,
            stats: RenderStats {
                photons_emitted: self.emitted,
                photons_stored: self.stored,
                global_photons_stored: self.global_stored,
                width: scene.camera.width,
                height: scene.camera.height,
                samples_per_pixel: settings.samples_per_pixel,
                threads: rayon::current_num_threads(),
                camera_rays,
                bytes_per_photon: self.caustic.bytes_per_photon(),
                passes: None,
                initial_radius: None,
                radius: None,
                times: PhaseTimes {
                    photon_tracing_ms: self.photon_tracing_ms,
                    tree_build_ms: self.tree_build_ms,
                    camera_pass_ms,
                    total_ms: millis(start),
                },
            },
        }
    }
}

/// The illumination map of every plane that asks for one (indexed like the scene's objects),
/// from the caustic photons and the object each landed on.
pub fn build_illumination_maps(
    scene: &Scene,
    photons: impl IntoIterator<Item = (crate::photon::Photon, u32)>,
) -> Vec<Option<IlluminationMap>> {
    let rays = scene.camera.rays();
    let bounds = scene.bounds();
    let (focus, limit) = if bounds.is_empty() {
        (scene.camera.look_at, 1e3)
    } else {
        let lights = scene
            .lights
            .iter()
            .filter_map(Light::position)
            .fold(bounds, Aabb::grow);
        (bounds.center(), 2.0 * (lights.max - lights.min).length())
    };
    let mut maps: Vec<Option<IlluminationMap>> = scene
        .objects
        .iter()
        .map(|o| match (&o.shape, o.map_scale) {
            (Shape::Plane(plane), Some(scale)) => Some(IlluminationMap::over_visible_extent(
                plane,
                scale,
                &rays,
                (scene.camera.width, scene.camera.height),
                focus,
                limit,
            )),
            _ => None,
        })
        .collect();
    for (photon, object) in photons {
        if let Some(Some(map)) = maps.get_mut(object as usize) {
            map.splat(&photon);
        }
    }
    maps
}
