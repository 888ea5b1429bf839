//! Where the camera samples of a pass go in their pixel: the stratified placement the
//! progressive and the combined integrators share, so that their images of one scene differ
//! only by what their paths do.
//!
//! Pixel `p`'s samples over the passes of a replicate are the points of the (2, 3) Halton
//! sequence — pass `i` takes points `index_in_replicate(i) · spp …` of it — rotated per pixel
//! and replicate (Cranley–Patterson), so that any number of passes stratifies the pixel and the
//! two replicates are independent ([`crate::integrator::passes`], "Replicates"). The point goes
//! through the reconstruction filter's importance sampling ([`FilterSampler::sample`]); a
//! camera with a lens takes a lens sample from the pixel's own stream of the pass.

use super::passes::{index_in_replicate, replicate_of};
use crate::camera::CameraRays;
use crate::filter::FilterSampler;
use crate::geometry::Ray;
use crate::sampling::{Rng, radical_inverse_2};

/// The placement of one pass's camera samples.
pub(crate) struct PixelSamples<'a> {
    rays: &'a CameraRays,
    filter: &'a FilterSampler,
    seed: u64,
    /// The random-stream domain of the integrator's camera samples.
    domain: u64,
    pass: u32,
    width: u32,
}

impl<'a> PixelSamples<'a> {
    /// The samples of pass `pass` of a render seeded by `seed`, in random-stream domain
    /// `domain`, on an image `width` pixels wide.
    pub(crate) fn new(
        rays: &'a CameraRays,
        filter: &'a FilterSampler,
        (seed, domain): (u64, u64),
        pass: u32,
        width: u32,
    ) -> Self {
        Self {
            rays,
            filter,
            seed,
            domain,
            pass,
            width,
        }
    }

    /// Calls `trace(ray, filter weight, stream)` for the `spp` samples of pixel `(x, y)`,
    /// with the pixel's random stream of the pass (which the lens samples come from first).
    pub(crate) fn for_each(
        &self,
        (x, y): (u32, u32),
        spp: u32,
        mut trace: impl FnMut(&Ray, f32, &mut Rng),
    ) {
        let pixel = u64::from(y) * u64::from(self.width) + u64::from(x);
        // Each replicate of the passes randomises the pixel's stratification on its own, so
        // that replicates are independent.
        let replicate = replicate_of(self.pass) as u64;
        let mut rotation = Rng::for_item(self.seed, self.domain, pixel ^ (replicate << 48));
        let rotate = (rotation.next_f32(), rotation.next_f32());
        let point = index_in_replicate(self.pass);
        let stream = (u64::from(self.pass) + 1) << 40 ^ pixel;
        let mut rng = Rng::for_item(self.seed, self.domain, stream);
        for s in 0..spp {
            let index = point.wrapping_mul(spp).wrapping_add(s);
            let u = fract(radical_inverse_2(index) + rotate.0);
            let v = fract(radical_inverse_3(index) + rotate.1);
            let (dx, dy, weight) = self.filter.sample(u, v);
            // A lens sample only for cameras that use one.
            let lens = if self.rays.uses_lens_sample() {
                (rng.next_f32(), rng.next_f32())
            } else {
                (0.5, 0.5)
            };
            let ray = self
                .rays
                .ray(x as f32 + 0.5 + dx, y as f32 + 0.5 + dy, lens);
            trace(&ray, weight, &mut rng);
        }
    }
}

/// `x` less its floor, in [0, 1).
#[inline]
fn fract(x: f32) -> f32 {
    x - x.floor()
}

/// The base-3 radical inverse of `i`, in [0, 1).
#[inline]
fn radical_inverse_3(mut i: u32) -> f32 {
    let mut result = 0.0f64;
    let mut scale = 1.0 / 3.0;
    while i > 0 {
        result += f64::from(i % 3) * scale;
        i /= 3;
        scale /= 3.0;
    }
    (result as f32).min(1.0 - f32::EPSILON)
}
