//! Area lights (Mitsuba's `area`): a shape of the scene that emits from its front side.

use super::sample::{EmissionPdf, EmissionSample, LightSample, Share};
use crate::color::Rgb;
use crate::geometry::shape::Shape;
use crate::geometry::{Frame, Hit, Ray, Vec3};
use crate::sampling::{cosine_hemisphere, hammersley};
use crate::texture::{ColorValue, TexPoint};
use std::f32::consts::PI;

/// Samples of the quadrature that integrates a textured area light's radiance over its shape.
const FLUX_SAMPLES: u32 = 1 << 14;

/// A shape of the scene that emits radiance from its front side (the side its outward normal
/// points to), the same in every direction (Lambertian). The radiance may be a texture on the
/// shape's texture coordinates (Mitsuba's textured area emitter).
///
/// Points on it are sampled uniformly by area, whether or not the radiance varies: the
/// estimate stays unbiased (the radiance is looked up where the sample lands), and the
/// density is the one [`AreaLight::pdf_li`] reports. Rays leave it from a uniform point in a
/// cosine-weighted direction (or one aimed by [`crate::light::aim::Targets`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// Index of the emitting object in the scene.
    pub object: usize,
    /// Emitted radiance, W/(m²·sr): a constant, or a texture looked up at the point's uv.
    pub radiance: ColorValue,
}

impl AreaLight {
    /// Emitted flux `π ∫ L dA` over `shape` (the light's object's shape): `π L A` for a
    /// constant radiance, a stratified quadrature over the shape for a texture.
    pub fn flux(&self, shape: &Shape) -> Rgb {
        let Some(area) = shape.area() else {
            return Rgb::ZERO;
        };
        match &self.radiance {
            crate::texture::Textured::Constant(c) => *c * (PI * area),
            crate::texture::Textured::Texture(t) => {
                let mut sum = glam::DVec3::ZERO;
                for i in 0..FLUX_SAMPLES {
                    let (u, v) = hammersley(i, FLUX_SAMPLES, (0.5 / FLUX_SAMPLES as f32, 0.0));
                    if let Some(hit) = shape.sample_hit(u, v) {
                        sum += t
                            .eval_rgb(crate::texture::TexPoint::new(
                                shape.surface(&hit).uv,
                                hit.prim,
                            ))
                            .as_dvec3();
                    }
                }
                (sum / f64::from(FLUX_SAMPLES)).as_vec3a() * (PI * area)
            }
        }
    }

    /// A point on `shape` (this light's object's shape) seen from `at`, uniform by area, from
    /// two uniform numbers; `None` behind the light (or for a shape without an area).
    #[inline]
    pub fn sample_li(&self, shape: &Shape, at: Vec3, u: (f32, f32)) -> Option<LightSample> {
        let area = shape.area()?;
        let hit = shape.sample_hit(u.0, u.1)?;
        let (y, n_y) = (hit.point, hit.normal);
        let to = y - at;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        let wi = to / distance;
        let cos_light = -wi.dot(n_y);
        if cos_light <= 0.0 || area <= 0.0 {
            return None;
        }
        // Sampling by area: pdf 1/A, i.e. d² / (A cos) per solid angle.
        let pdf = d2 / (area * cos_light);
        let radiance = self.radiance_at(shape, &hit);
        Some(LightSample {
            point: y,
            normal: n_y,
            wi,
            distance,
            radiance,
            contribution: radiance / pdf,
            pdf,
            delta: false,
        })
    }

    /// The solid-angle density with which [`AreaLight::sample_li`] picks the point `y`
    /// (outward normal `n_y`) of `shape`, seen from `at`: it depends on the shape alone (0
    /// behind it).
    #[inline]
    pub fn pdf_li(shape: &Shape, at: Vec3, y: Vec3, n_y: Vec3) -> f32 {
        let Some(area) = shape.area() else {
            return 0.0;
        };
        let to = y - at;
        let d2 = to.length_squared();
        let cos_light = -to.dot(n_y) / d2.sqrt();
        if cos_light <= 0.0 || area <= 0.0 {
            return 0.0;
        }
        d2 / (area * cos_light)
    }

    /// The radiance at the surface point `hit` of `shape`.
    #[inline]
    fn radiance_at(&self, shape: &Shape, hit: &Hit) -> Rgb {
        self.radiance
            .eval_with(|| TexPoint::new(shape.surface(hit).uv, hit.prim))
    }

    /// A point of `shape` uniform by area from two uniform numbers, with the shape's area.
    #[inline]
    pub fn sample_point(shape: &Shape, u: (f32, f32)) -> Option<(Hit, f32)> {
        let area = shape.area()?;
        let hit = shape.sample_hit(u.0, u.1)?;
        Some((hit, area))
    }

    /// A ray leaving `shape` from a uniform point (two uniform numbers `u_position`) in a
    /// cosine-weighted direction (two more, `u_direction`).
    #[inline]
    pub fn sample_emission(
        &self,
        shape: &Shape,
        u_position: (f32, f32),
        u_direction: (f32, f32),
    ) -> Option<EmissionSample> {
        let (hit, area) = Self::sample_point(shape, u_position)?;
        Some(self.emission_cosine(shape, &hit, area, u_direction))
    }

    /// A ray leaving the point `hit` of `shape` (of area `area`) in a cosine-weighted
    /// direction from two uniform numbers.
    #[inline]
    pub fn emission_cosine(
        &self,
        shape: &Shape,
        hit: &Hit,
        area: f32,
        (u, v): (f32, f32),
    ) -> EmissionSample {
        let (point, normal) = (hit.point, hit.normal);
        let frame = Frame::from_normal(normal);
        let local = cosine_hemisphere(u, v);
        let dir = frame.to_world(local);
        EmissionSample {
            ray: Ray::spawn(point, normal, dir),
            point,
            normal,
            radiance: self.radiance_at(shape, hit),
            cos: local.z,
            pdf_position: 1.0 / area,
            pdf_direction: local.z / PI,
            delta_position: false,
            delta_direction: false,
            share: Share::times(PI * area),
            drops_dark: false,
        }
    }

    /// A ray leaving the point `hit` of `shape` (of area `area`) along `dir`, drawn by another
    /// sampler with the density `1 / solid_angle` (aimed at the specular objects); `None`
    /// behind the surface.
    #[inline]
    pub fn emission_toward(
        &self,
        shape: &Shape,
        hit: &Hit,
        area: f32,
        dir: Vec3,
        solid_angle: f32,
    ) -> Option<EmissionSample> {
        let (point, normal) = (hit.point, hit.normal);
        let cos = dir.dot(normal);
        (cos > 0.0).then(|| EmissionSample {
            ray: Ray::spawn(point, normal, dir),
            point,
            normal,
            radiance: self.radiance_at(shape, hit),
            cos,
            pdf_position: 1.0 / area,
            pdf_direction: 1.0 / solid_angle,
            delta_position: false,
            delta_direction: false,
            share: Share::times(cos * area * solid_angle),
            drops_dark: false,
        })
    }

    /// The densities of [`AreaLight::sample_emission`] for a ray leaving `shape` at a point of
    /// outward normal `normal` along the unit direction `dir`: `1/A` by area, `cos/π` over
    /// directions (0 behind the surface). The radiance's texture does not enter: points are
    /// drawn uniformly whatever it is.
    pub fn pdf_emission(shape: &Shape, normal: Vec3, dir: Vec3) -> EmissionPdf {
        let area = shape.area().unwrap_or(0.0);
        EmissionPdf {
            position: if area > 0.0 { 1.0 / area } else { 0.0 },
            direction: dir.dot(normal).max(0.0) / PI,
        }
    }
}
