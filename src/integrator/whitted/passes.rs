//! How the Whitted integrator renders pass `i`: one whole render of the scene seeded by
//! [`pass_seed`](crate::integrator::passes::pass_seed)`(seed, i)` — its caustic photons, their
//! illumination maps and kd-tree, then the classic ray tracer at the scene's samples per pixel.

use super::{Caustics, Whitted};
use crate::integrator::camera_pass::camera_pass;
use crate::integrator::passes::{PassContext, PassImage};
use crate::integrator::photon_maps::{PhotonMaps, millis};
use crate::scene::Scene;
use std::time::Instant;

/// Renders `scene` once with its own seed; `None` if `context` said to stop during the
/// camera pass.
pub fn render(scene: &Scene, context: &PassContext<'_>) -> Option<PassImage> {
    let start = Instant::now();
    let maps = PhotonMaps::trace(scene, context.progress, false);
    let camera_start = Instant::now();
    let whitted = Whitted::new(
        scene,
        Caustics {
            map: &maps.caustic,
            illumination: &maps.illumination,
        },
    );
    // Two closures rather than one that asks: the RGB pass stays the code it was.
    let rendered = if scene.settings.spectral {
        camera_pass(scene, context, |ray, rng, scratch| {
            whitted.spectral_radiance(ray, rng, scratch)
        })?
    } else {
        camera_pass(scene, context, |ray, _rng, scratch| {
            whitted.radiance(ray, scratch)
        })?
    };
    Some(maps.pass_image(scene, rendered, millis(camera_start), start))
}
