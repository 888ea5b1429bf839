//! Mitsuba's `envmap` emitter: an equirectangular (latitude–longitude) image of the radiance
//! arriving from every direction at infinity.
//!
//! # Mitsuba's conventions, followed exactly
//!
//! A world direction `d` is taken into the map's frame by the inverse of `to_world`, then to
//! image coordinates by `u = atan2(x, −z) / 2π`, `v = acos(y) / π`: the map's +y is up
//! (`v = 0`, the top row), and the centre column (`u = 1/2`) looks along +z. The lookup is
//! Mitsuba's, which differs from a `bitmap` texture's: the image gets a copy of its first
//! column appended on the right (so that `u` wraps), `u` is shifted by half a texel, and rows
//! sit at `v = j / (H − 1)` (the first and last rows *on* the poles), so column `i` of a `W`
//! wide image is seen at `u = (i + ½) / W` and row `j` at `v = j / (H − 1)`, bilinearly
//! interpolated between. `scale` multiplies the result.
//!
//! # Importance sampling
//!
//! Directions are drawn from a piecewise-constant density over the `W × (H − 1)` cells of
//! that bilinear grid (a [`Distribution2D`]), each cell weighted by the exact integral over it
//! of the interpolated luminance times `sin θ` — the solid angle a cell of the image covers —
//! so the density over solid angle follows the radiance closely, and is positive wherever the
//! radiance is. A point `(s, t)` of the unit square is the direction at `θ = π t`,
//! `φ = 2π (s + ½ / W)`, and `dω = 2π² sin θ ds dt`, so the solid-angle density is
//! `p(s, t) / (2π² sin θ)` ([`EnvironmentLight::pdf`], which the path tracer's multiple
//! importance sampling uses for rays that leave the scene). `mis_compensation` (Karlík et al.
//! 2019, as Mitsuba has it) subtracts the mean luminance from every texel before weighting:
//! the density then leaves the dim parts to BSDF sampling.

use super::aim::EntryDisc;
use super::sample::{EmissionPdf, EmissionSample, LightSample};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::sampling::{Distribution2D, DistributionError};
use crate::texture::{Bitmap, luminance};
use glam::{DVec3, Mat3A, Vec2};
use std::f32::consts::PI;
use std::f64::consts::PI as PI64;
use std::fmt;
use std::sync::Arc;

/// Why an environment map cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    /// Smaller than Mitsuba allows (2 × 3 texels).
    #[error("the environment map is {width} × {height} texels; it must be at least 2 × 3")]
    TooSmall {
        /// Width in texels.
        width: usize,
        /// Height in texels.
        height: usize,
    },
    /// `to_world` is not a rotation (or a reflection).
    #[error(
        "an environment map's `to_world` must be a rotation (no scale, shear or translation matters, but scale and shear would distort the directions)"
    )]
    NotARotation,
    /// `scale` is negative or not finite.
    #[error("`scale` must be a finite number at least 0, found {0}")]
    BadScale(f32),
}

/// An environment map: radiance from every direction at infinity, from an equirectangular
/// image (see the module documentation for the conventions).
#[derive(Clone, PartialEq)]
pub struct EnvironmentLight {
    bitmap: Bitmap,
    scale: f32,
    to_world: Mat3A,
    to_local: Mat3A,
    mis_compensation: bool,
    /// The sampling density and the radiance integral; `None` for a map that is black
    /// everywhere (it emits nothing).
    sampling: Option<Arc<Sampling>>,
}

#[derive(Clone, Debug, PartialEq)]
struct Sampling {
    distribution: Distribution2D,
    /// `∫ L dω` over the sphere, per channel (scale included).
    integral: Rgb,
}

impl fmt::Debug for EnvironmentLight {
    /// A summary (the sampling tables hold millions of numbers).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("EnvironmentLight")
            .field("bitmap", &self.bitmap)
            .field("scale", &self.scale)
            .field("to_world", &self.to_world)
            .field("mis_compensation", &self.mis_compensation)
            .finish()
    }
}

impl EnvironmentLight {
    /// The environment of `bitmap` (linear radiance, W/(m²·sr), before `scale`), turned by
    /// `to_world` (its linear part: a rotation or reflection).
    pub fn new(
        bitmap: Bitmap,
        scale: f32,
        to_world: Mat3A,
        mis_compensation: bool,
    ) -> Result<Self, EnvironmentError> {
        let (width, height) = (bitmap.width(), bitmap.height());
        if width < 2 || height < 3 {
            return Err(EnvironmentError::TooSmall { width, height });
        }
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(EnvironmentError::BadScale(scale));
        }
        if !is_rotation(&to_world) {
            return Err(EnvironmentError::NotARotation);
        }
        let mut light = Self {
            bitmap,
            scale,
            to_world,
            to_local: to_world.transpose(),
            mis_compensation,
            sampling: None,
        };
        light.sampling = light.build_sampling().map(Arc::new);
        Ok(light)
    }

    /// The image.
    pub fn bitmap(&self) -> &Bitmap {
        &self.bitmap
    }

    /// The factor on the image's values.
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// The rotation from the map's frame to the world.
    pub fn to_world(&self) -> Mat3A {
        self.to_world
    }

    fn width(&self) -> usize {
        self.bitmap.width()
    }

    fn height(&self) -> usize {
        self.bitmap.height()
    }

    /// Half a texel in `u`: Mitsuba's shift of the lookup grid against the image.
    fn half_texel(&self) -> f32 {
        0.5 / self.width() as f32
    }

    /// Texel `(x, y)` of the image with its first column repeated at `x = W`.
    #[inline]
    fn texel(&self, x: usize, y: usize) -> Rgb {
        let x = if x >= self.width() {
            x - self.width()
        } else {
            x
        };
        self.bitmap.texel(x, y)
    }

    /// The radiance arriving from the world direction `d` (unit; the direction a ray that
    /// leaves the scene travels in).
    #[inline]
    pub fn radiance(&self, d: Vec3) -> Rgb {
        self.radiance_local(self.to_local * d)
    }

    /// The radiance from the direction `d` in the map's frame.
    fn radiance_local(&self, d: Vec3) -> Rgb {
        let uv = direction_to_uv(d);
        let (w, h) = (self.width(), self.height());
        let u = wrap01(uv.x - self.half_texel());
        let v = wrap01(uv.y);
        let x = u * w as f32;
        let y = v * (h - 1) as f32;
        // `as usize` takes NaN to 0; the weights below are then NaN, cleaned by the caller's
        // sanitising (directions here are unit, so this does not happen).
        let px = (x as usize).min(w - 1);
        let py = (y as usize).min(h - 2);
        let (wx, wy) = (x - px as f32, y - py as f32);
        let row = |j: usize| self.texel(px, j) * (1.0 - wx) + self.texel(px + 1, j) * wx;
        (row(py) * (1.0 - wy) + row(py + 1) * wy) * self.scale
    }

    /// A direction toward the environment from two uniform numbers, with the radiance from it
    /// and its solid-angle density; `None` for a black map or a sample on a pole.
    #[inline]
    pub fn sample(&self, u: (f32, f32)) -> Option<(Vec3, Rgb, f32)> {
        let sampling = self.sampling.as_ref()?;
        let (p, pdf) = sampling.distribution.sample(Vec2::new(u.0, u.1));
        let theta = PI * p.y;
        let phi = 2.0 * PI * (p.x + self.half_texel());
        let (sin_theta, cos_theta) = theta.sin_cos();
        if !(sin_theta > 0.0 && pdf > 0.0) {
            return None;
        }
        let (sin_phi, cos_phi) = phi.sin_cos();
        let local = Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta);
        let radiance = self.radiance_local(local);
        let world = (self.to_world * local).normalize();
        Some((world, radiance, pdf / (2.0 * PI * PI * sin_theta)))
    }

    /// The solid-angle density with which [`EnvironmentLight::sample`] picks the world
    /// direction `d`.
    #[inline]
    pub fn pdf(&self, d: Vec3) -> f32 {
        let Some(sampling) = &self.sampling else {
            return 0.0;
        };
        let local = self.to_local * d;
        let uv = direction_to_uv(local);
        let s = wrap01(uv.x - self.half_texel());
        let sin_theta = (local.x * local.x + local.z * local.z).sqrt();
        if sin_theta.is_nan() || sin_theta <= 0.0 {
            return 0.0;
        }
        // A direction a hair from a pole may round to `v` = 1, outside the density's square.
        let t = uv.y.min(1.0 - f32::EPSILON / 2.0);
        sampling.distribution.pdf(Vec2::new(s, t)) / (2.0 * PI * PI * sin_theta)
    }

    /// A direction toward the environment seen from `at`, from two uniform numbers
    /// ([`EnvironmentLight::sample`]); `None` for a black map or a sample on a pole.
    #[inline]
    pub fn sample_li(&self, at: Vec3, u: (f32, f32)) -> Option<LightSample> {
        let (wi, radiance, pdf) = self.sample(u)?;
        Some(LightSample::at_infinity(
            at,
            wi,
            radiance,
            radiance / pdf,
            pdf,
        ))
    }

    /// The density of [`EnvironmentLight::sample_li`] toward the unit direction `d`.
    #[inline]
    pub fn pdf_li(&self, d: Vec3) -> f32 {
        self.pdf(d)
    }

    /// A ray entering the scene through `disc`: its direction the opposite of one toward the
    /// environment from two uniform numbers `u` (the radiance from `w` travels along `−w`), its
    /// entry point from three more (`u_position`, the third picking an aimed disc's target).
    #[inline]
    pub fn sample_emission(
        &self,
        disc: &EntryDisc,
        u: (f32, f32),
        u_position: [f32; 3],
    ) -> Option<EmissionSample> {
        let (w, radiance, pdf) = self.sample(u)?;
        disc.emission(-w, radiance, Some(pdf), u_position)
    }

    /// The densities of [`EnvironmentLight::sample_emission`] for a ray along the unit
    /// direction `d` through the point `point` (any point of its line).
    pub fn pdf_emission(&self, disc: &EntryDisc, point: Vec3, d: Vec3) -> EmissionPdf {
        EmissionPdf {
            position: disc.pdf(point, d),
            direction: self.pdf(-d),
        }
    }

    /// `∫ L dω` over the sphere of directions, per channel: the flux that enters the scene
    /// through a disc of radius `r` is `π r²` times it.
    pub fn radiance_integral(&self) -> Rgb {
        self.sampling.as_ref().map_or(Rgb::ZERO, |s| s.integral)
    }

    /// The density over the bilinear grid's cells and the radiance integral.
    fn build_sampling(&self) -> Option<Sampling> {
        let (w, h) = (self.width(), self.height());
        let lum: Vec<f64> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| f64::from(luminance(self.bitmap.texel(x, y))))
            .collect();
        let offset = if self.mis_compensation {
            let mean = lum.iter().sum::<f64>() / lum.len() as f64;
            let min = lum.iter().copied().fold(f64::INFINITY, f64::min);
            // A (nearly) constant map would lose all its weight: compensation is off then,
            // as in Mitsuba.
            if mean - min <= 0.01 * mean { 0.0 } else { mean }
        } else {
            0.0
        };
        // Integrals over one row band `[θ_j, θ_j+1]` of sin θ times the bilinear weights of
        // its upper and lower rows.
        let dtheta = PI64 / (h - 1) as f64;
        let bands: Vec<(f64, f64)> = (0..h - 1)
            .map(|j| {
                let (t0, t1) = (j as f64 * dtheta, (j + 1) as f64 * dtheta);
                let s0 = t0.cos() - t1.cos();
                let s1 = (-dtheta * t1.cos() + t1.sin() - t0.sin()) / dtheta;
                (s0 - s1, s1)
            })
            .collect();
        let dphi = 2.0 * PI64 / w as f64;
        let texel_lum = |x: usize, y: usize| (lum[y * w + x % w] - offset).max(0.0);
        let mut weights = Vec::with_capacity(w * (h - 1));
        let mut integral = DVec3::ZERO;
        for (j, &(upper, lower)) in bands.iter().enumerate() {
            for i in 0..w {
                let top = 0.5 * (texel_lum(i, j) + texel_lum(i + 1, j));
                let bottom = 0.5 * (texel_lum(i, j + 1) + texel_lum(i + 1, j + 1));
                weights.push(((top * upper + bottom * lower) * dphi) as f32);
                let top = 0.5 * (self.texel(i, j) + self.texel(i + 1, j)).as_dvec3();
                let bottom = 0.5 * (self.texel(i, j + 1) + self.texel(i + 1, j + 1)).as_dvec3();
                integral += (top * upper + bottom * lower) * dphi;
            }
        }
        let distribution = match Distribution2D::new(&weights, w, h - 1) {
            Ok(d) => d,
            Err(DistributionError::Zero) => return None,
            Err(e) => unreachable!("texels are finite and non-negative: {e}"),
        };
        Some(Sampling {
            distribution,
            integral: (integral * f64::from(self.scale)).as_vec3a(),
        })
    }
}

/// Mitsuba's map of a direction in the environment's frame to image coordinates:
/// `(atan2(x, −z) / 2π, acos(y) / π)`, `u` in (−1/2, 1/2].
#[inline]
fn direction_to_uv(d: Vec3) -> Vec2 {
    Vec2::new(
        d.x.atan2(-d.z) * (0.5 / PI),
        d.y.clamp(-1.0, 1.0).acos() * (1.0 / PI),
    )
}

/// `x − ⌊x⌋`, kept below 1 (rounding can make it 1 for a tiny negative `x`).
#[inline]
fn wrap01(x: f32) -> f32 {
    let f = x - x.floor();
    if f >= 1.0 { 0.0 } else { f }
}

/// Whether a linear map is a rotation or a reflection (orthonormal columns, to rounding).
pub(crate) fn is_rotation(m: &Mat3A) -> bool {
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let tolerance = 1e-4;
    cols.iter().all(|c| (c.length() - 1.0).abs() <= tolerance)
        && [(0, 1), (0, 2), (1, 2)]
            .iter()
            .all(|&(i, j)| cols[i].dot(cols[j]).abs() <= tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{Rng, chi2};
    use crate::texture::{BitmapOptions, Channels};

    /// A small map with a bright spot, colour, and a dark band.
    fn map(width: usize, height: usize) -> Bitmap {
        let mut texels = Vec::with_capacity(width * height * 3);
        for y in 0..height {
            for x in 0..width {
                let base = 0.2 + 0.1 * ((x * 7 + y * 3) % 5) as f32;
                let spot = if (x, y) == (width / 3, height / 3) {
                    30.0
                } else {
                    0.0
                };
                let band = if y == height / 2 { 0.0 } else { 1.0 };
                texels.extend_from_slice(&[
                    (base + spot) * band,
                    (0.5 * base + spot) * band,
                    (2.0 * base + spot) * band,
                ]);
            }
        }
        Bitmap::from_texels(
            width,
            height,
            Channels::Rgb,
            texels,
            &BitmapOptions::default(),
        )
        .unwrap()
    }

    fn turned() -> Mat3A {
        Mat3A::from_rotation_y(0.7) * Mat3A::from_rotation_x(-0.4)
    }

    #[test]
    fn texels_are_seen_where_mitsuba_puts_them() {
        let (w, h) = (8, 5);
        let light = EnvironmentLight::new(map(w, h), 2.0, Mat3A::IDENTITY, false).unwrap();
        // (The first and last rows lie on the poles, where every column is the same
        // direction: Mitsuba's map sees the pole's row at u = atan2(0, −0) / 2π = ½ there.)
        for (x, y) in [(0, 1), (3, 1), (7, 2), (5, 3), (2, 3)] {
            // Column x at u = (x + ½)/W, row y at v = y/(H − 1).
            let u = (x as f32 + 0.5) / w as f32;
            let v = y as f32 / (h - 1) as f32;
            let (theta, phi) = (PI * v, 2.0 * PI * u);
            let d = Vec3::new(
                phi.sin() * theta.sin(),
                theta.cos(),
                -phi.cos() * theta.sin(),
            );
            let got = light.radiance(d);
            let want = light.bitmap.texel(x, y) * 2.0;
            assert!(
                (got - want).abs().max_element() < 1e-4 * (1.0 + want.max_element()),
                "texel ({x}, {y}): {got} vs {want}"
            );
        }
        // Up is the top row, +z the seam's opposite (the centre column at u = ½ looks along +z).
        assert!((direction_to_uv(Vec3::Y).y).abs() < 1e-6);
        assert!((direction_to_uv(Vec3::Z).x - 0.5).abs() < 1e-6);
        // Between the last column and the first, the map wraps.
        let d = Vec3::new(0.0, 0.0, -1.0);
        let want = (light.bitmap.texel(w - 1, 2) + light.bitmap.texel(0, 2)) * 0.5 * 2.0;
        let got = light.radiance(d);
        // d = −z is u = 0: half-way between column W − 1 (at u = 1 − ½/W) and 0 (at ½/W).
        let v = direction_to_uv(d).y * (h - 1) as f32;
        assert!((v - 2.0).abs() < 1e-5);
        assert!((got - want).abs().max_element() < 1e-4, "{got} vs {want}");
    }

    #[test]
    fn sampled_directions_follow_the_reported_density() {
        let light = EnvironmentLight::new(map(16, 9), 1.5, turned(), false).unwrap();
        // Histogram over (cos θ, φ) in the world frame: equal-solid-angle bins.
        let (bx, by) = (24, 16);
        let samples = 300_000u64;
        let mut counts = vec![0.0; bx * by];
        for i in 0..samples {
            let mut rng = Rng::for_item(7, 0, i);
            let Some((d, radiance, pdf)) = light.sample((rng.next_f32(), rng.next_f32())) else {
                continue;
            };
            assert!((d.length() - 1.0).abs() < 1e-4);
            let reported = light.pdf(d);
            assert!(
                (pdf - reported).abs() <= 2e-3 * pdf,
                "density {pdf} vs pdf() {reported} at {d}"
            );
            // (Off the poles, where the map's rows meet and rounding moves `u` far.)
            if d.dot(light.to_world.y_axis).abs() < 0.999 {
                let again = light.radiance(d);
                assert!(
                    (radiance - again).abs().max_element() < 1e-3 * again.max_element().max(1.0),
                    "{radiance} vs {again} at {d}"
                );
            }
            let (u, v) = sphere_cell(d);
            counts[((v * by as f64) as usize).min(by - 1) * bx
                + ((u * bx as f64) as usize).min(bx - 1)] += 1.0;
        }
        // The density over (u, v) = (φ / 2π, (1 − cos θ) / 2) is 4π p(ω).
        let expected = chi2::expected_2d(bx, by, samples as f64, |u, v| {
            let phi = 2.0 * PI64 * u;
            let cos = 1.0 - 2.0 * v;
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let d = Vec3::new(
                (sin * phi.cos()) as f32,
                (sin * phi.sin()) as f32,
                cos as f32,
            );
            4.0 * PI64 * f64::from(light.pdf(d))
        });
        chi2::assert_fits(&counts, &expected, "environment map directions");
    }

    /// Equal-area coordinates of a world direction: `(φ / 2π, (1 − z) / 2)`.
    fn sphere_cell(d: Vec3) -> (f64, f64) {
        let phi = f64::from(d.y).atan2(f64::from(d.x));
        let u = (phi / (2.0 * PI64)).rem_euclid(1.0);
        (u, (1.0 - f64::from(d.z)) * 0.5)
    }

    #[test]
    fn the_density_integrates_to_one_and_the_integral_is_the_radiance_integral() {
        for compensation in [false, true] {
            let light = EnvironmentLight::new(map(12, 7), 1.0, turned(), compensation).unwrap();
            // Midpoint rule over (cos θ, φ): equal-solid-angle cells.
            let n = 400;
            let (mut total_pdf, mut total_radiance) = (0.0f64, DVec3::ZERO);
            for j in 0..n {
                for i in 0..n {
                    let cos = 1.0 - 2.0 * (j as f64 + 0.5) / n as f64;
                    let phi = 2.0 * PI64 * (i as f64 + 0.5) / n as f64;
                    let sin = (1.0 - cos * cos).sqrt();
                    let d = Vec3::new(
                        (sin * phi.cos()) as f32,
                        (sin * phi.sin()) as f32,
                        cos as f32,
                    );
                    let dw = 4.0 * PI64 / (n * n) as f64;
                    total_pdf += f64::from(light.pdf(d)) * dw;
                    total_radiance += light.radiance(d).as_dvec3() * dw;
                }
            }
            assert!(
                (total_pdf - 1.0).abs() < 5e-3,
                "{compensation}: {total_pdf}"
            );
            let integral = light.radiance_integral().as_dvec3();
            let gap = ((total_radiance - integral) / integral).abs().max_element();
            assert!(gap < 5e-3, "{total_radiance} vs {integral}");
        }
    }

    #[test]
    fn mis_compensation_leaves_dim_directions_to_other_strategies() {
        let plain = EnvironmentLight::new(map(12, 7), 1.0, Mat3A::IDENTITY, false).unwrap();
        let compensated = EnvironmentLight::new(map(12, 7), 1.0, Mat3A::IDENTITY, true).unwrap();
        // The spot's direction gets more of the density, the dim ones less.
        let spot = {
            let (u, v) = ((4.0 + 0.5) / 12.0, 2.0 / 6.0);
            let (theta, phi) = (PI * v, 2.0 * PI * u);
            Vec3::new(
                phi.sin() * theta.sin(),
                theta.cos(),
                -phi.cos() * theta.sin(),
            )
        };
        assert!(compensated.pdf(spot) > plain.pdf(spot));
        // A constant map keeps its plain density.
        let flat = Bitmap::from_texels(
            4,
            3,
            Channels::Grey,
            vec![1.0; 12],
            &BitmapOptions::default(),
        )
        .unwrap();
        let a = EnvironmentLight::new(flat.clone(), 1.0, Mat3A::IDENTITY, true).unwrap();
        let b = EnvironmentLight::new(flat, 1.0, Mat3A::IDENTITY, false).unwrap();
        assert_eq!(a.pdf(Vec3::X), b.pdf(Vec3::X));
    }

    #[test]
    fn bad_maps_are_refused_and_black_ones_emit_nothing() {
        let tiny =
            Bitmap::from_texels(2, 2, Channels::Grey, vec![1.0; 4], &Default::default()).unwrap();
        assert!(matches!(
            EnvironmentLight::new(tiny, 1.0, Mat3A::IDENTITY, false),
            Err(EnvironmentError::TooSmall { .. })
        ));
        assert_eq!(
            EnvironmentLight::new(
                map(4, 3),
                1.0,
                Mat3A::from_diagonal(glam::Vec3::splat(2.0)),
                false
            )
            .unwrap_err(),
            EnvironmentError::NotARotation
        );
        let black =
            Bitmap::from_texels(4, 3, Channels::Grey, vec![0.0; 12], &Default::default()).unwrap();
        let light = EnvironmentLight::new(black, 1.0, Mat3A::IDENTITY, false).unwrap();
        assert!(light.sample((0.3, 0.6)).is_none());
        assert_eq!(light.pdf(Vec3::Y), 0.0);
        assert_eq!(light.radiance_integral(), Rgb::ZERO);
    }
}
