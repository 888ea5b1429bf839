//! What the combined integrator's walks share: the light paths and the photon paths of media
//! are handed out to threads alike, camera and photon paths in media cross null boundaries
//! alike, and the walks measure their segments alike.

use crate::geometry::{Ray, Vec3};
use crate::material::Material;
use crate::scene::{Scene, SceneHit};
use rayon::prelude::*;
use std::ops::Range;

/// Paths traced per parallel work item; fixed, so that the pass does not depend on the thread
/// count.
pub(super) const CHUNK: u64 = 1024;

/// Paths `0..count` traced in parallel, `CHUNK` of them into each of `chunks` (resized to
/// hold them, what each held before kept for the caller to clear): `trace(chunk, paths)`.
pub(super) fn trace_in_chunks<C: Default + Send>(
    chunks: &mut Vec<C>,
    count: u64,
    trace: impl Fn(&mut C, Range<u64>) + Sync,
) {
    let n = count.div_ceil(CHUNK) as usize;
    chunks.resize_with(n, C::default);
    chunks.truncate(n);
    chunks.par_iter_mut().enumerate().for_each(|(c, chunk)| {
        let c = c as u64;
        trace(chunk, c * CHUNK..((c + 1) * CHUNK).min(count));
    });
}

/// The material of the surface `found`, or none at a null boundary, which the path crosses into
/// the medium beyond: the path's medium and ray move on and the crossing is counted (a count
/// of crossings in a row, which a material restarts).
pub(super) fn material_or_crossing<'s>(
    scene: &'s Scene,
    found: &SceneHit<'_>,
    (medium, ray, crossings): (&mut Option<u32>, &mut Ray, &mut u32),
) -> Option<&'s Material> {
    let hit = &found.hit;
    let material = scene.material_of(found.object);
    if let Material::Null(_) = material {
        *medium = found.object.media.after(*medium, ray.dir, hit.normal);
        *ray = Ray::spawn(hit.point, hit.normal, ray.dir);
        *crossings += 1;
        return None;
    }
    *crossings = 0;
    Some(material)
}

/// The squared length of a path segment from `from` to `to`, never zero (a segment between
/// two vertices at one point would divide its densities by it).
#[inline]
pub(super) fn segment_length2(from: Vec3, to: Vec3) -> f32 {
    (to - from).length_squared().max(f32::MIN_POSITIVE)
}
