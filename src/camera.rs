//! The pinhole camera.

use crate::geometry::{Ray, Vec3};

/// A pinhole camera looking from `position` at `look_at`, with a vertical field of view.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// The point the view centre passes through.
    pub look_at: Vec3,
    /// Up hint; need not be orthogonal to the view direction but must not be parallel to it.
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_degrees: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

/// The camera reduced to what ray generation needs.
#[derive(Clone, Copy, Debug)]
pub struct CameraRays {
    origin: Vec3,
    /// World vector from the image centre to its right edge, at unit distance.
    right: Vec3,
    /// World vector from the image centre to its top edge, at unit distance.
    up: Vec3,
    forward: Vec3,
    width: f32,
    height: f32,
}

impl Camera {
    /// Prepares ray generation. The loader has checked that the basis is not degenerate.
    pub fn rays(&self) -> CameraRays {
        let forward = (self.look_at - self.position).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let tan_half = (self.fov_y_degrees.to_radians() * 0.5).tan();
        let aspect = self.width as f32 / self.height as f32;
        CameraRays {
            origin: self.position,
            right: right * (tan_half * aspect),
            up: up * tan_half,
            forward,
            width: self.width as f32,
            height: self.height as f32,
        }
    }
}

impl CameraRays {
    /// The primary ray through the image position `(x, y)` in pixels, `(0, 0)` at the top-left
    /// corner of the image and `(width, height)` at the bottom-right.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let sx = 2.0 * x / self.width - 1.0;
        let sy = 1.0 - 2.0 * y / self.height;
        let dir = (self.forward + self.right * sx + self.up * sy).normalize();
        Ray::new(self.origin, dir)
    }

    /// The continuous image position `(x, y)` where the world point `p` appears, if it is in
    /// front of the camera (for projecting bounds onto the image).
    pub fn project(&self, p: Vec3) -> Option<(f32, f32)> {
        let v = p - self.origin;
        let z = v.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let sx = v.dot(self.right) / (z * self.right.length_squared());
        let sy = v.dot(self.up) / (z * self.up.length_squared());
        Some((
            (sx + 1.0) * 0.5 * self.width,
            (1.0 - sy) * 0.5 * self.height,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            position: Vec3::new(0.0, 1.0, 10.0),
            look_at: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 60.0,
            width: 200,
            height: 100,
        }
    }

    #[test]
    fn centre_ray_looks_at_the_target_and_edges_match_the_fov() {
        let rays = camera().rays();
        let c = rays.ray(100.0, 50.0);
        assert!((c.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
        let top = rays.ray(100.0, 0.0);
        let angle = top.dir.dot(c.dir).acos().to_degrees();
        assert!((angle - 30.0).abs() < 1e-3, "{angle}");
        // Right of the image is +x when looking down -z with +y up.
        assert!(rays.ray(200.0, 50.0).dir.x > 0.0);
    }

    #[test]
    fn projection_inverts_ray_generation() {
        let rays = camera().rays();
        let r = rays.ray(37.0, 81.0);
        let (x, y) = rays.project(r.at(5.0)).unwrap();
        assert!((x - 37.0).abs() < 1e-3 && (y - 81.0).abs() < 1e-3);
    }
}
