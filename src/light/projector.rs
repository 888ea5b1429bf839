//! Mitsuba's `projector` emitter: an image projected from a point, the reciprocal of a
//! perspective camera.
//!
//! The projector sits at the origin of its frame (`to_world`, as a Mitsuba camera's: local +z
//! forward, +y up, +x to the left) and projects its `irradiance` texture onto the plane
//! `z = 1` in front of it, through the perspective camera's map from directions to image
//! coordinates with the horizontal field of view `fov` (the texture's resolution gives the
//! aspect ratio: `1` for a constant): a point of local coordinates `p` lies at
//! `u = ½ − ½ p.x / (p.z tan(fov/2))`, `v = ½ − ½ a p.y / (p.z tan(fov/2))`, `a` the aspect,
//! `(0, 0)` the image's top left. As in Mitsuba, the irradiance on that plane is
//! `π · scale · E(u, v)`, so the radiant intensity toward a direction at angle θ from the axis
//! is `I = π · scale · E(u, v) / cos³ θ` (the plane's area per solid angle is `1 / cos³ θ`),
//! and the flux is `π · scale · A · mean(E)`, `A = 4 tan²(fov/2) / a` the plane's lit area.
//!
//! A delta light: found only by next-event estimation. Photons take directions in proportion
//! to the texture (a density over its texels, positive wherever the bilinear lookup can be) or
//! are aimed at the specular objects like a point light's.

use super::sample::{EmissionPdf, EmissionSample, LightSample, Share};
use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::sampling::Distribution2D;
use crate::texture::{ColorValue, Texture, Textured, UvTransform};
use glam::{Mat3A, Vec2};
use std::f32::consts::PI;
use std::sync::Arc;

/// A projector: an image projected from a point with a field of view.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectorLight {
    /// Where the projector is.
    pub position: Vec3,
    /// Its frame (columns: local x to the left, y up, z forward, as unit vectors).
    to_world: Mat3A,
    to_local: Mat3A,
    /// What is projected: the irradiance on the plane at distance 1, before `π · scale`.
    irradiance: ColorValue,
    scale: f32,
    /// `tan(fov_x / 2)`.
    tan_half_fov: f32,
    /// Width over height of the texture (1 for a constant).
    aspect: f32,
    /// A density over the texture's texels for photons; `None`: uniform over the image.
    sampling: Option<Arc<Distribution2D>>,
}

impl ProjectorLight {
    /// A projector at `position` with the frame `to_world` (a rotation whose third column is
    /// the direction it points in), projecting `irradiance` times `scale` with the horizontal
    /// field of view `fov_x_degrees`.
    pub fn new(
        position: Vec3,
        to_world: Mat3A,
        irradiance: ColorValue,
        scale: f32,
        fov_x_degrees: f32,
    ) -> Self {
        let (width, height) = resolution(&irradiance);
        let mut light = Self {
            position,
            to_world,
            to_local: to_world.transpose(),
            irradiance,
            scale,
            tan_half_fov: (0.5 * fov_x_degrees).to_radians().tan(),
            aspect: width as f32 / height as f32,
            sampling: None,
        };
        light.sampling = light.texel_density().map(Arc::new);
        light
    }

    /// The direction the projector points in.
    pub fn axis(&self) -> Vec3 {
        self.to_world.z_axis
    }

    /// The image coordinates of the local direction (or point) `p`, if the image covers it.
    #[inline]
    fn uv_of(&self, p: Vec3) -> Option<Vec2> {
        if p.z <= 0.0 {
            return None;
        }
        let k = 0.5 / (p.z * self.tan_half_fov);
        let uv = Vec2::new(0.5 - k * p.x, 0.5 - k * self.aspect * p.y);
        ((0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)).then_some(uv)
    }

    /// The local unit direction through the image point `uv`.
    #[inline]
    fn direction_of(&self, uv: Vec2) -> Vec3 {
        let x = (1.0 - 2.0 * uv.x) * self.tan_half_fov;
        let y = (1.0 - 2.0 * uv.y) * self.tan_half_fov / self.aspect;
        Vec3::new(x, y, 1.0).normalize()
    }

    /// Area of the lit part of the plane at distance 1.
    fn image_area(&self) -> f32 {
        4.0 * self.tan_half_fov * self.tan_half_fov / self.aspect
    }

    /// The radiant intensity (W/sr) toward the world direction `d` (unit, from the
    /// projector): `π · scale · E(u, v) / cos³ θ` inside the image, zero outside.
    #[inline]
    pub fn intensity(&self, d: Vec3) -> Rgb {
        let local = self.to_local * d;
        let Some(uv) = self.uv_of(local) else {
            return Rgb::ZERO;
        };
        let cos = local.z;
        self.irradiance.eval(uv.into()) * (PI * self.scale / (cos * cos * cos))
    }

    /// The light seen from `at`: its one direction, intensity / distance²; `None` outside
    /// the image (or where it is black).
    #[inline]
    pub fn sample_li(&self, at: Vec3) -> Option<LightSample> {
        let to = self.position - at;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        let wi = to / distance;
        let intensity = self.intensity(-wi);
        (intensity.max_element() > 0.0)
            .then(|| LightSample::delta(self.position, wi, distance, intensity / d2))
    }

    /// A ray leaving the projector from two uniform numbers, its direction drawn in
    /// proportion to the texture (uniform over the image without a density); `None` where
    /// the image is black. The density over directions is the image point's density over the
    /// unit square divided by `A cos³ θ` (the plane's area per solid angle, `A` its lit area).
    pub fn sample_emission(&self, u: (f32, f32)) -> Option<EmissionSample> {
        let (uv, pdf) = match &self.sampling {
            Some(d) => d.sample(Vec2::new(u.0, u.1)),
            None => (Vec2::new(u.0, u.1), 1.0),
        };
        let e = self.irradiance.eval(uv.into());
        if pdf.is_nan() || pdf <= 0.0 || e.max_element() <= 0.0 {
            return None;
        }
        let local = self.direction_of(uv);
        let dir = (self.to_world * local).normalize();
        let cos3 = local.z * local.z * local.z;
        Some(EmissionSample {
            ray: Ray::new(self.position, dir),
            point: self.position,
            normal: dir,
            radiance: e * (PI * self.scale / cos3),
            cos: 1.0,
            pdf_position: 1.0,
            pdf_direction: pdf / (self.image_area() * cos3),
            delta_position: true,
            delta_direction: false,
            share: Share::Whole(e * (PI * self.scale * self.image_area() / pdf)),
            drops_dark: false,
        })
    }

    /// A ray leaving the projector along `dir`, drawn by another sampler with the density
    /// `1 / solid_angle` (a projection map's).
    #[inline]
    pub fn emission_toward(&self, dir: Vec3, solid_angle: f32) -> EmissionSample {
        EmissionSample::from_point(self.position, dir, self.intensity(dir), solid_angle, true)
    }

    /// The densities of [`ProjectorLight::sample_emission`] along the unit world direction
    /// `dir`: a delta position; 0 outside the image.
    pub fn pdf_emission(&self, dir: Vec3) -> EmissionPdf {
        let local = self.to_local * dir;
        let direction = self.uv_of(local).map_or(0.0, |uv| {
            let pdf = match &self.sampling {
                Some(d) => d.pdf(uv),
                None => 1.0,
            };
            let cos = local.z / local.length();
            pdf / (self.image_area() * cos * cos * cos)
        });
        EmissionPdf {
            position: 1.0,
            direction,
        }
    }

    /// Emitted flux: `π · scale · A · mean(E)`.
    pub fn flux(&self) -> Rgb {
        self.irradiance.mean() * (PI * self.scale * self.image_area())
    }

    /// The density over texels for a bitmap looked up without `to_uv`: each texel's cell
    /// weighted by the mean of the bilinear lookup at its corners, edge midpoints and centre,
    /// which is positive wherever the lookup is anywhere in the cell (a bilinear patch that
    /// vanishes at the corners of a rectangle vanishes on it).
    fn texel_density(&self) -> Option<Distribution2D> {
        let Textured::Texture(texture) = &self.irradiance else {
            return None;
        };
        let Texture::Bitmap(bitmap) = texture.as_ref() else {
            return None;
        };
        if bitmap.options().to_uv != UvTransform::IDENTITY {
            return None;
        }
        let (w, h) = (bitmap.width(), bitmap.height());
        let mut weights = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                let mut sum = 0.0;
                for j in 0..3 {
                    for i in 0..3 {
                        let uv = Vec2::new(
                            (x as f32 + 0.5 * i as f32) / w as f32,
                            (y as f32 + 0.5 * j as f32) / h as f32,
                        );
                        let c = bitmap.eval_rgb(uv);
                        sum += (c.x + c.y + c.z) / 3.0;
                    }
                }
                weights.push(sum / 9.0);
            }
        }
        Distribution2D::new(&weights, w, h).ok()
    }
}

/// Mitsuba's `resolution()` of a projector's texture: a bitmap's size, `1 × 1` otherwise.
pub fn resolution(irradiance: &ColorValue) -> (usize, usize) {
    match irradiance {
        Textured::Texture(t) => match t.as_ref() {
            Texture::Bitmap(b) => (b.width(), b.height()),
            _ => (1, 1),
        },
        Textured::Constant(_) => (1, 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{Bitmap, BitmapOptions, Channels};

    fn image() -> ColorValue {
        // 4 × 2 texels, a bright one and black ones.
        let texels = vec![
            0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, //
            4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.1, 0.0, 9.0, 9.0, 9.0,
        ];
        Textured::texture(Texture::Bitmap(
            Bitmap::from_texels(4, 2, Channels::Rgb, texels, &BitmapOptions::default()).unwrap(),
        ))
    }

    fn projector(irradiance: ColorValue) -> ProjectorLight {
        let frame = Mat3A::from_rotation_y(0.4) * Mat3A::from_rotation_x(0.3);
        ProjectorLight::new(Vec3::new(1.0, 2.0, 3.0), frame, irradiance, 1.5, 50.0)
    }

    #[test]
    fn a_constant_projection_lights_its_plane_evenly() {
        let p = projector(Rgb::splat(2.0).into());
        // On the plane z = 1 the irradiance I cos θ / d² is π · scale · E everywhere.
        for (x, y) in [(0.0, 0.0), (0.3, -0.2), (-0.45, 0.4)] {
            let local = Vec3::new(x, y, 1.0);
            let d = local.length();
            let dir = p.to_world * (local / d);
            let irradiance = p.intensity(dir) * ((local.z / d) / (d * d));
            assert!((irradiance.x - PI * 1.5 * 2.0).abs() < 1e-4, "{irradiance}");
        }
        // Outside the image nothing; behind it nothing.
        assert_eq!(
            p.intensity(p.to_world * Vec3::new(0.9, 0.0, 1.0).normalize()),
            Rgb::ZERO
        );
        assert_eq!(p.intensity(-p.axis()), Rgb::ZERO);
    }

    #[test]
    fn the_image_is_seen_as_a_camera_sees_it() {
        let p = projector(image());
        // The top left texel (black) is toward +x (left) and +y (up); the top row's second
        // texel is lit.
        let t = p.tan_half_fov;
        let a = p.aspect;
        let toward = |u: f32, v: f32| {
            p.to_world * Vec3::new((1.0 - 2.0 * u) * t, (1.0 - 2.0 * v) * t / a, 1.0).normalize()
        };
        assert!(p.intensity(toward(0.125, 0.25)).max_element() < 1e-4);
        assert!(p.intensity(toward(0.375, 0.25)).z > 0.0);
        // uv_of inverts direction_of.
        for (u, v) in [(0.1, 0.9), (0.5, 0.5), (0.77, 0.23)] {
            let uv = p.uv_of(p.direction_of(Vec2::new(u, v))).unwrap();
            assert!((uv - Vec2::new(u, v)).length() < 1e-5);
        }
    }

    #[test]
    fn photons_carry_the_flux_and_follow_the_intensity() {
        for irradiance in [image(), Rgb::new(1.0, 0.5, 0.25).into()] {
            let p = projector(irradiance);
            // The photons' mean power is the flux.
            let n = 1 << 16;
            let mut sum = glam::DVec3::ZERO;
            for i in 0..n {
                let (u, v) = crate::sampling::hammersley(i, n, (0.3, 0.1));
                if let Some(sample) = p.sample_emission((u, v)) {
                    let dir = sample.ray.dir;
                    assert!((dir.length() - 1.0).abs() < 1e-5);
                    assert!(p.intensity(dir).max_element() > 0.0);
                    sum += sample.flux().as_dvec3();
                }
            }
            let mean = sum / f64::from(n);
            let flux = p.flux().as_dvec3();
            let gap = ((mean - flux) / flux).abs().max_element();
            assert!(gap < 2e-3, "photons {mean} vs flux {flux}");
            // ∫ I dω over the sphere (midpoint rule in the image plane) is the flux too.
            let k = 512;
            let mut integral = glam::DVec3::ZERO;
            let t = p.tan_half_fov;
            for j in 0..k {
                for i in 0..k {
                    let x = (1.0 - 2.0 * (i as f32 + 0.5) / k as f32) * t;
                    let y = (1.0 - 2.0 * (j as f32 + 0.5) / k as f32) * t / p.aspect;
                    let local = Vec3::new(x, y, 1.0);
                    let d = local.length();
                    // dω = cos θ dA / d², cos θ = 1/d on the plane z = 1.
                    let dw = (p.image_area() / (k * k) as f32) / (d * d * d);
                    integral += (p.intensity(p.to_world * (local / d)) * dw).as_dvec3();
                }
            }
            let gap = ((integral - flux) / flux).abs().max_element();
            assert!(gap < 2e-2, "∫ I dω {integral} vs flux {flux}");
        }
    }
}
