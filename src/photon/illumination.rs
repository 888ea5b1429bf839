//! Illumination maps (Arvo 1986): photon energy accumulated into a texture laid over a plane.
//!
//! A plane with a `map_scale` gets a grid of texels, each standing for `map_scale` world units²,
//! over the part of the plane the camera can see. Photons landing on the plane splat their
//! energy, weighted by `max(n·l, 0)`, into the four nearest texels (bilinear weights, so the
//! energy over any region is preserved), and the camera pass reads the density back with the
//! same bilinear filter: the result estimates the photons' irradiance `Σ E cos θ / area`.

use super::Photon;
use crate::camera::CameraRays;
use crate::geometry::shape::Plane;
use crate::geometry::{Frame, Vec3};

/// At most this many texels along either side of a map; a finer `map_scale` over a wide view
/// is clipped to the texels around the scene's objects.
pub const MAX_TEXELS_PER_SIDE: usize = 4096;

/// The illumination map of one plane.
#[derive(Clone, Debug)]
pub struct IlluminationMap {
    origin: Vec3,
    frame: Frame,
    texel_size: f32,
    /// Plane coordinates (along `frame.s`, `frame.t`) of texel (0, 0)'s centre.
    min_u: f32,
    min_v: f32,
    width: usize,
    height: usize,
    /// Energy (RGB, cosine-weighted) per texel.
    energy: Vec<[f32; 3]>,
}

impl IlluminationMap {
    /// An empty map over `plane`, covering the plane coordinates `[u0, u1] × [v0, v1]`, with
    /// texels of `map_scale` world units².
    pub fn new(plane: &Plane, map_scale: f32, u_range: (f32, f32), v_range: (f32, f32)) -> Self {
        let frame = Frame::from_normal(plane.normal);
        let texel_size = map_scale.sqrt();
        let cells = |lo: f32, hi: f32| {
            (((hi - lo) / texel_size).ceil() as usize + 1).clamp(1, MAX_TEXELS_PER_SIDE)
        };
        let width = cells(u_range.0, u_range.1);
        let height = cells(v_range.0, v_range.1);
        // Centre the grid on the range, so that clipping keeps the middle.
        let mid_u = 0.5 * (u_range.0 + u_range.1);
        let mid_v = 0.5 * (v_range.0 + v_range.1);
        Self {
            origin: plane.point,
            frame,
            texel_size,
            min_u: mid_u - 0.5 * (width as f32 - 1.0) * texel_size,
            min_v: mid_v - 0.5 * (height as f32 - 1.0) * texel_size,
            width,
            height,
            energy: vec![[0.0; 3]; width * height],
        }
    }

    /// A map over the part of `plane` the camera sees, bounded to `limit` world units around
    /// `focus` (the centre of the scene's objects) where the view reaches the horizon.
    pub fn over_visible_extent(
        plane: &Plane,
        map_scale: f32,
        camera: &CameraRays,
        image: (u32, u32),
        focus: Vec3,
        limit: f32,
    ) -> Self {
        let frame = Frame::from_normal(plane.normal);
        let to_uv = |p: Vec3| {
            let d = p - plane.point;
            (d.dot(frame.s), d.dot(frame.t))
        };
        let (fu, fv) = to_uv(focus);
        let (mut u0, mut u1, mut v0, mut v1) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
        const STEPS: u32 = 32;
        for j in 0..=STEPS {
            for i in 0..=STEPS {
                let x = image.0 as f32 * i as f32 / STEPS as f32;
                let y = image.1 as f32 * j as f32 / STEPS as f32;
                let ray = camera.ray(x, y, (0.5, 0.5));
                if let Some(hit) = plane.intersect(&ray, f32::INFINITY) {
                    let (u, v) = to_uv(hit.point);
                    let u = u.clamp(fu - limit, fu + limit);
                    let v = v.clamp(fv - limit, fv + limit);
                    u0 = u0.min(u);
                    u1 = u1.max(u);
                    v0 = v0.min(v);
                    v1 = v1.max(v);
                }
            }
        }
        if u0 > u1 {
            // The camera never sees the plane: a single texel keeps the map valid and empty.
            (u0, u1, v0, v1) = (fu, fu, fv, fv);
        }
        Self::new(plane, map_scale, (u0, u1), (v0, v1))
    }

    /// World area of one texel.
    pub fn texel_area(&self) -> f32 {
        self.texel_size * self.texel_size
    }

    /// Continuous texel coordinates of a world point on the plane.
    fn texel_coords(&self, p: Vec3) -> (f32, f32) {
        let d = p - self.origin;
        (
            (d.dot(self.frame.s) - self.min_u) / self.texel_size,
            (d.dot(self.frame.t) - self.min_v) / self.texel_size,
        )
    }

    /// The four texels around `(x, y)` with their bilinear weights; texels off the map get no
    /// index.
    fn bilinear(&self, x: f32, y: f32) -> [(Option<usize>, f32); 4] {
        let x0 = x.floor();
        let y0 = y.floor();
        let fx = x - x0;
        let fy = y - y0;
        let index = |xi: f32, yi: f32| {
            if xi >= 0.0 && yi >= 0.0 && (xi as usize) < self.width && (yi as usize) < self.height {
                Some(yi as usize * self.width + xi as usize)
            } else {
                None
            }
        };
        [
            (index(x0, y0), (1.0 - fx) * (1.0 - fy)),
            (index(x0 + 1.0, y0), fx * (1.0 - fy)),
            (index(x0, y0 + 1.0), (1.0 - fx) * fy),
            (index(x0 + 1.0, y0 + 1.0), fx * fy),
        ]
    }

    /// Adds a photon's cosine-weighted energy.
    pub fn splat(&mut self, photon: &Photon) {
        let cos = (-photon.direction).dot(self.frame.n).abs();
        let e = photon.power * cos;
        let (x, y) = self.texel_coords(photon.position);
        for (index, w) in self.bilinear(x, y) {
            if let Some(i) = index {
                let t = &mut self.energy[i];
                t[0] += e.x * w;
                t[1] += e.y * w;
                t[2] += e.z * w;
            }
        }
    }

    /// The irradiance the photons deliver at `p` (energy per world unit², cosine-weighted),
    /// bilinearly filtered.
    pub fn irradiance(&self, p: Vec3) -> Vec3 {
        let (x, y) = self.texel_coords(p);
        let mut sum = Vec3::ZERO;
        for (index, w) in self.bilinear(x, y) {
            if let Some(i) = index {
                sum += Vec3::from_array(self.energy[i]) * w;
            }
        }
        sum / self.texel_area()
    }
}
