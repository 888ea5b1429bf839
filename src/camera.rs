//! The camera models: a closed set (pinhole perspective, thin lens, orthographic), sharing a
//! frame, an image size, a near clipping distance and an optional crop window of a larger film.
//!
//! Ray generation takes the continuous image position and a 2D lens sample (used by the thin
//! lens only). The pinhole path is the one every existing scene takes; it stays as it was,
//! bit for bit.

use crate::geometry::{Ray, Vec3};

/// How the camera projects the scene onto the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// A pinhole camera with a vertical field of view in degrees, in (0, 180).
    Perspective {
        /// Vertical field of view, degrees.
        fov_y_degrees: f32,
    },
    /// A perspective camera whose lens is a disc: points at `focus_distance` along the view
    /// axis are sharp, others are blurred by the aperture (depth of field).
    ThinLens {
        /// Vertical field of view, degrees.
        fov_y_degrees: f32,
        /// Radius of the lens, world units (> 0).
        aperture_radius: f32,
        /// Distance along the view axis of the plane in focus, world units (> 0).
        focus_distance: f32,
    },
    /// Parallel rays along the view direction from a rectangle centred on the camera, its
    /// width following from the image's aspect ratio.
    Orthographic {
        /// Half the height of the visible rectangle, world units.
        half_height: f32,
    },
}

/// The part of a larger film the image shows (Mitsuba's `crop_offset` and `crop_width`):
/// the projection is that of the whole film, the pixels those of the window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crop {
    /// Width over height of the whole film.
    pub film_aspect: f32,
    /// The window's left and right edges, as fractions of the film's width.
    pub x: (f32, f32),
    /// Its top and bottom edges, as fractions of the film's height.
    pub y: (f32, f32),
}

/// Which way the image's x axis runs relative to the view direction and the up vector.
///
/// caustic's and Mitsuba's cameras are right-handed: the image's right is `forward × up`.
/// pbrt's camera space is left-handed: a `LookAt` puts the image's right along `up × forward`,
/// so the same eye, target and up give the mirror image of a Mitsuba camera's. A pbrt scene
/// read with its own camera keeps its handedness, and so is not mirrored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Handedness {
    /// Image right is `forward × up` (caustic, Mitsuba).
    #[default]
    Right,
    /// Image right is `up × forward` (pbrt's `LookAt`).
    Left,
}

/// A camera looking from `position` at `look_at`.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Eye position (the lens centre, or the centre of the orthographic rectangle).
    pub position: Vec3,
    /// The point the view centre passes through.
    pub look_at: Vec3,
    /// Up hint; need not be orthogonal to the view direction but must not be parallel to it.
    pub up: Vec3,
    /// The camera model.
    pub projection: Projection,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Camera rays start this far along the view axis (0: at the eye).
    pub near_clip: f32,
    /// The window of a larger film the image is, if any.
    pub crop: Option<Crop>,
    /// Which side of the view the image's right is on.
    pub handedness: Handedness,
}

impl Camera {
    /// A pinhole camera with a vertical field of view in degrees, no clipping and no crop.
    pub fn pinhole(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_y_degrees: f32,
        width: u32,
        height: u32,
    ) -> Self {
        Self {
            position,
            look_at,
            up,
            projection: Projection::Perspective { fov_y_degrees },
            width,
            height,
            near_clip: 0.0,
            crop: None,
            handedness: Handedness::Right,
        }
    }

    /// The vertical field of view of a perspective or thin-lens camera.
    pub fn fov_y_degrees(&self) -> Option<f32> {
        match self.projection {
            Projection::Perspective { fov_y_degrees }
            | Projection::ThinLens { fov_y_degrees, .. } => Some(fov_y_degrees),
            Projection::Orthographic { .. } => None,
        }
    }

    /// Prepares ray generation. The loader has checked that the basis is not degenerate.
    pub fn rays(&self) -> CameraRays {
        let forward = (self.look_at - self.position).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let right = match self.handedness {
            Handedness::Right => right,
            Handedness::Left => -right,
        };
        let aspect = match self.crop {
            Some(c) => c.film_aspect,
            None => self.width as f32 / self.height as f32,
        };
        let (half_x, half_y) = match self.projection {
            Projection::Perspective { fov_y_degrees }
            | Projection::ThinLens { fov_y_degrees, .. } => {
                let tan_half = (fov_y_degrees.to_radians() * 0.5).tan();
                (tan_half * aspect, tan_half)
            }
            Projection::Orthographic { half_height } => (half_height * aspect, half_height),
        };
        let model = match self.projection {
            Projection::Perspective { .. } => Model::Pinhole,
            Projection::ThinLens {
                aperture_radius,
                focus_distance,
                ..
            } => Model::ThinLens {
                aperture_radius,
                focus_distance,
            },
            Projection::Orthographic { .. } => Model::Orthographic,
        };
        CameraRays {
            origin: self.position,
            right: right * half_x,
            up: up * half_y,
            forward,
            width: self.width as f32,
            height: self.height as f32,
            model,
            near_clip: self.near_clip,
            window: self.crop.map(|c| (c.x, c.y)),
        }
    }
}

/// What ray generation needs of the camera model.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Model {
    Pinhole,
    ThinLens {
        aperture_radius: f32,
        focus_distance: f32,
    },
    Orthographic,
}

/// A world point seen by a pinhole camera ([`CameraRays::connect`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraConnection {
    /// Image position, pixels from the top-left corner.
    pub x: f32,
    /// Image position, pixels from the top.
    pub y: f32,
    /// Unit direction from the point to the eye.
    pub to_camera: Vec3,
    /// Distance from the point to the eye.
    pub distance: f32,
    /// Solid-angle density of the camera's direction towards the point, per pixel.
    pub pdf: f32,
}

/// The camera reduced to what ray generation needs.
#[derive(Clone, Copy, Debug)]
pub struct CameraRays {
    origin: Vec3,
    /// World vector from the image centre to its right edge: at unit distance for the
    /// perspective models, the half-width for the orthographic one.
    right: Vec3,
    /// World vector from the image centre to its top edge, likewise.
    up: Vec3,
    forward: Vec3,
    width: f32,
    height: f32,
    model: Model,
    near_clip: f32,
    /// The crop window's horizontal and vertical spans, as fractions of the film.
    window: Option<((f32, f32), (f32, f32))>,
}

impl CameraRays {
    /// Whether rays depend on the lens sample (only then need callers draw one).
    pub fn uses_lens_sample(&self) -> bool {
        matches!(self.model, Model::ThinLens { .. })
    }

    /// The screen position in [-1, 1]² (x right, y up) of the image position `(x, y)`.
    #[inline]
    fn screen(&self, x: f32, y: f32) -> (f32, f32) {
        match self.window {
            None => (2.0 * x / self.width - 1.0, 1.0 - 2.0 * y / self.height),
            Some(((x0, x1), (y0, y1))) => {
                let u = x0 + (x1 - x0) * (x / self.width);
                let v = y0 + (y1 - y0) * (y / self.height);
                (2.0 * u - 1.0, 1.0 - 2.0 * v)
            }
        }
    }

    /// The primary ray through the image position `(x, y)` in pixels, `(0, 0)` at the top-left
    /// corner of the image and `(width, height)` at the bottom-right; `lens` is a point of
    /// [0, 1)² that picks the point on the lens (thin lens only).
    #[inline]
    pub fn ray(&self, x: f32, y: f32, lens: (f32, f32)) -> Ray {
        let (sx, sy) = self.screen(x, y);
        let ray = match self.model {
            Model::Pinhole => {
                let dir = (self.forward + self.right * sx + self.up * sy).normalize();
                Ray::new(self.origin, dir)
            }
            Model::ThinLens {
                aperture_radius,
                focus_distance,
            } => {
                // The point in focus, then a ray to it from a uniform point of the lens disc.
                let focus = self.forward + self.right * sx + self.up * sy;
                let target = self.origin + focus * focus_distance;
                let r = aperture_radius * lens.0.sqrt();
                let phi = std::f32::consts::TAU * lens.1;
                let side = self.right.normalize();
                let up = self.up.normalize();
                let origin = self.origin + side * (r * phi.cos()) + up * (r * phi.sin());
                Ray::new(origin, (target - origin).normalize())
            }
            Model::Orthographic => {
                Ray::new(self.origin + self.right * sx + self.up * sy, self.forward)
            }
        };
        if self.near_clip > 0.0 {
            // Start on the near plane, `near_clip` along the view axis (Mitsuba's near_t).
            let t = self.near_clip / ray.dir.dot(self.forward);
            return Ray::new(ray.at(t), ray.dir);
        }
        ray
    }

    /// Whether paths can be joined to the camera (light tracing): a pinhole, whose position is
    /// one point and whose image a point projects onto in one place. A thin lens would need
    /// its lens sampled, an orthographic camera sees along one direction only.
    pub fn is_pinhole(&self) -> bool {
        matches!(self.model, Model::Pinhole)
    }

    /// The area of one pixel on the image plane at unit distance in front of the eye
    /// (perspective models): the camera samples a pixel's directions with the solid-angle
    /// density `1 / (area · cos³θ)` at `θ` from the view axis ([`Self::direction_pdf`]).
    fn pixel_area(&self) -> f32 {
        let (wx, wy) = match self.window {
            None => (1.0, 1.0),
            Some(((x0, x1), (y0, y1))) => (x1 - x0, y1 - y0),
        };
        let w = 2.0 * self.right.length() * wx / self.width;
        let h = 2.0 * self.up.length() * wy / self.height;
        w * h
    }

    /// The solid-angle density with which a pinhole camera, taking one sample per pixel,
    /// sends a ray along the unit direction `dir`, per pixel (0 behind it, and for the models
    /// that cannot be connected to: [`Self::is_pinhole`]).
    #[inline]
    pub fn direction_pdf(&self, dir: Vec3) -> f32 {
        let cos = dir.dot(self.forward);
        if !self.is_pinhole() || cos <= 0.0 {
            return 0.0;
        }
        1.0 / (self.pixel_area() * cos * cos * cos)
    }

    /// Where a pinhole camera sees the world point `p`: the image position, the unit
    /// direction from `p` to the eye, the distance, and the solid-angle density of the
    /// camera's direction towards `p` ([`Self::direction_pdf`]). `None` if the camera is not a
    /// pinhole or `p` lies behind it, nearer than its near clip, or outside the image widened
    /// by `margin` pixels (a reconstruction filter's reach).
    pub fn connect(&self, p: Vec3, margin: f32) -> Option<CameraConnection> {
        if !self.is_pinhole() {
            return None;
        }
        let to_eye = self.origin - p;
        let distance = to_eye.length();
        if distance.is_nan() || distance <= 0.0 {
            return None;
        }
        let dir = -to_eye / distance;
        let z = dir.dot(self.forward) * distance;
        if z <= self.near_clip.max(0.0) {
            return None;
        }
        let (x, y) = self.project(p)?;
        if x < -margin || y < -margin || x > self.width + margin || y > self.height + margin {
            return None;
        }
        Some(CameraConnection {
            x,
            y,
            to_camera: -dir,
            distance,
            pdf: self.direction_pdf(dir),
        })
    }

    /// The continuous image position `(x, y)` where the world point `p` appears, if it is in
    /// front of the camera (for projecting bounds onto the image). For the thin lens, where
    /// the lens centre sees it.
    pub fn project(&self, p: Vec3) -> Option<(f32, f32)> {
        let v = p - self.origin;
        let z = v.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let depth = match self.model {
            Model::Orthographic => 1.0,
            _ => z,
        };
        let sx = v.dot(self.right) / (depth * self.right.length_squared());
        let sy = v.dot(self.up) / (depth * self.up.length_squared());
        let (u, w) = ((sx + 1.0) * 0.5, (1.0 - sy) * 0.5);
        let (u, w) = match self.window {
            None => (u, w),
            Some(((x0, x1), (y0, y1))) => ((u - x0) / (x1 - x0), (w - y0) / (y1 - y0)),
        };
        Some((u * self.width, w * self.height))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::pinhole(
            Vec3::new(0.0, 1.0, 10.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::Y,
            60.0,
            200,
            100,
        )
    }

    const CENTRE: (f32, f32) = (0.5, 0.5);

    #[test]
    fn centre_ray_looks_at_the_target_and_edges_match_the_fov() {
        let rays = camera().rays();
        let c = rays.ray(100.0, 50.0, CENTRE);
        assert!((c.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
        let top = rays.ray(100.0, 0.0, CENTRE);
        let angle = top.dir.dot(c.dir).acos().to_degrees();
        assert!((angle - 30.0).abs() < 1e-3, "{angle}");
        // Right of the image is +x when looking down -z with +y up.
        assert!(rays.ray(200.0, 50.0, CENTRE).dir.x > 0.0);
        assert!(!rays.uses_lens_sample());
    }

    #[test]
    fn a_left_handed_camera_sees_the_mirror_image() {
        let right = camera().rays();
        let mut c = camera();
        c.handedness = Handedness::Left;
        let left = c.rays();
        for (x, y) in [(0.0, 0.0), (37.0, 81.0), (200.0, 50.0)] {
            let (a, b) = (right.ray(x, y, CENTRE).dir, left.ray(x, y, CENTRE).dir);
            // The camera looks down -z: the mirror is x ↦ -x.
            assert!(
                (a.x + b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6,
                "{a} {b}"
            );
            let r = left.ray(x, y, CENTRE);
            let (px, py) = left.project(r.at(3.0)).unwrap();
            assert!((px - x).abs() < 1e-3 && (py - y).abs() < 1e-3);
        }
    }

    #[test]
    fn projection_inverts_ray_generation() {
        let mut cameras = vec![camera()];
        let mut ortho = camera();
        ortho.projection = Projection::Orthographic { half_height: 1.5 };
        cameras.push(ortho);
        let mut cropped = camera();
        cropped.crop = Some(Crop {
            film_aspect: 2.0,
            x: (0.25, 0.75),
            y: (0.5, 1.0),
        });
        cameras.push(cropped);
        for c in cameras {
            let rays = c.rays();
            let r = rays.ray(37.0, 81.0, CENTRE);
            let (x, y) = rays.project(r.at(5.0)).unwrap();
            assert!((x - 37.0).abs() < 1e-3 && (y - 81.0).abs() < 1e-3, "{c:?}");
        }
    }

    #[test]
    fn a_crop_window_shows_its_part_of_the_whole_film() {
        let full = camera().rays();
        let mut c = camera();
        // The right half of the film, rendered 100 × 100.
        c.width = 100;
        c.crop = Some(Crop {
            film_aspect: 2.0,
            x: (0.5, 1.0),
            y: (0.0, 1.0),
        });
        let cropped = c.rays();
        for (x, y) in [(0.0, 0.0), (30.5, 70.25), (100.0, 100.0)] {
            let a = cropped.ray(x, y, CENTRE).dir;
            let b = full.ray(100.0 + x, y, CENTRE).dir;
            assert!((a - b).length() < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn orthographic_rays_are_parallel_and_span_the_rectangle() {
        let mut c = camera();
        c.projection = Projection::Orthographic { half_height: 1.0 };
        let rays = c.rays();
        let corner = rays.ray(200.0, 0.0, CENTRE);
        assert_eq!(corner.dir, Vec3::new(0.0, 0.0, -1.0));
        assert!((corner.origin - Vec3::new(2.0, 2.0, 10.0)).length() < 1e-6);
    }

    #[test]
    fn thin_lens_rays_meet_on_the_focus_plane_and_start_on_the_lens() {
        let mut c = camera();
        c.projection = Projection::ThinLens {
            fov_y_degrees: 60.0,
            aperture_radius: 0.5,
            focus_distance: 4.0,
        };
        let rays = c.rays();
        assert!(rays.uses_lens_sample());
        let pinhole = camera().rays();
        let mut rng = crate::sampling::Rng::for_item(3, 0, 0);
        for _ in 0..100 {
            let (x, y) = (rng.next_f32() * 200.0, rng.next_f32() * 100.0);
            let lens = (rng.next_f32(), rng.next_f32());
            let r = rays.ray(x, y, lens);
            // On the lens: in the plane z = 10, within the aperture.
            assert!((r.origin.z - 10.0).abs() < 1e-5);
            let off = r.origin - Vec3::new(0.0, 1.0, 10.0);
            assert!(off.length() <= 0.5 + 1e-5);
            // Through the point the pinhole ray reaches at depth 4.
            let p = pinhole.ray(x, y, CENTRE);
            let target = p.at(4.0 / -p.dir.z);
            let t = (10.0 - target.z) / -r.dir.z;
            assert!((r.at(t) - target).length() < 1e-4, "{:?}", r.at(t) - target);
        }
    }

    #[test]
    fn the_near_clip_moves_the_origin_onto_the_near_plane() {
        let mut c = camera();
        c.near_clip = 2.0;
        let r = c.rays().ray(0.0, 0.0, CENTRE);
        assert!((r.origin.z - 8.0).abs() < 1e-5, "{r:?}");
        let p = camera().rays().ray(0.0, 0.0, CENTRE);
        assert_eq!(r.dir, p.dir);
    }
}
