//! How the photon-mapping integrator renders pass `i`: one whole render of the scene seeded by
//! [`pass_seed`](crate::integrator::passes::pass_seed)`(seed, i)` — its caustic photons (and
//! global ones, with the global map), their maps, then the camera pass at the scene's samples
//! per pixel.

use super::{Maps, PhotonMapping};
use crate::integrator::camera_pass::camera_pass;
use crate::integrator::passes::{PassContext, PassImage};
use crate::integrator::photon_maps::{PhotonMaps, millis};
use crate::scene::Scene;
use std::time::Instant;

/// Renders `scene` once with its own seed; `None` if `context` said to stop during the
/// camera pass.
pub fn render(scene: &Scene, context: &PassContext<'_>) -> Option<PassImage> {
    let start = Instant::now();
    let maps = PhotonMaps::trace(scene, context.progress, scene.settings.global_map);
    let camera_start = Instant::now();
    let pm = PhotonMapping::new(
        scene,
        Maps {
            caustic: &maps.caustic,
            global: maps.global.as_ref(),
        },
    );
    let rendered = camera_pass(scene, context, |ray, rng, scratch| {
        pm.radiance(ray, rng, scratch)
    })?;
    Some(maps.pass_image(scene, rendered, millis(camera_start), start))
}
