//! The spot light (Mitsuba's `spot`): a cone of light from a point, optionally through a
//! projected texture.

use super::sample::{EmissionPdf, EmissionSample, LightSample};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::sampling::uniform_cone;
use crate::texture::Texture;
use glam::Vec2;
use std::sync::Arc;

/// A spot light with Mitsuba's `spot` convention: full intensity inside `beam_width`, a linear
/// falloff in angle out to `cutoff`, nothing beyond.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotLight {
    /// Position in world space.
    pub position: Vec3,
    /// Frame whose `n` axis is the direction the spot points in.
    pub frame: Frame,
    /// Radiant intensity on the axis, W/sr.
    pub intensity: Rgb,
    /// Half-angle of the cone beyond which nothing is emitted, radians.
    pub cutoff: f32,
    /// Half-angle within which the intensity is full, radians (at most `cutoff`).
    pub beam_width: f32,
    /// Mitsuba's `texture`: an image the spot projects, multiplying its intensity.
    pub texture: Option<SpotTexture>,
}

/// The texture a spot light projects, in the spot's own frame (Mitsuba's `to_world`: local x
/// and y across the beam, z along it). A direction of local coordinates `d` looks the texture
/// up at `u = ½ + ½ d.x / (d.z tan cutoff)`, `v = ½ + ½ d.y / (d.z tan cutoff)`, so that the
/// image spans the square the cutoff cone is inscribed in, as in Mitsuba.
#[derive(Clone, Debug, PartialEq)]
pub struct SpotTexture {
    /// The projected colours (shared, as every texture is).
    pub texture: Arc<Texture>,
    /// World direction of the spot's local x axis (unit, perpendicular to its axis): u grows
    /// along it.
    pub x: Vec3,
    /// World direction of its local y axis: v grows along it.
    pub y: Vec3,
}

impl SpotLight {
    /// What the spot emits toward the unit world direction `dir`, relative to its axis
    /// intensity: the falloff times the projected texture's colour there (white without one).
    #[inline]
    pub fn profile(&self, dir: Vec3) -> Rgb {
        let cos_theta = dir.dot(self.frame.n);
        let falloff = self.falloff(cos_theta);
        if falloff <= 0.0 {
            return Rgb::ZERO;
        }
        match &self.texture {
            None => Rgb::splat(falloff),
            Some(t) => {
                let k = 0.5 / (cos_theta * self.cutoff.tan());
                let uv = Vec2::new(0.5 + dir.dot(t.x) * k, 0.5 + dir.dot(t.y) * k);
                t.texture.eval_rgb(uv.into()) * falloff
            }
        }
    }

    /// The radiant intensity toward the unit world direction `dir`, W/sr.
    #[inline]
    pub fn emitted(&self, dir: Vec3) -> Rgb {
        self.intensity * self.profile(dir)
    }

    /// The fraction of the axis intensity emitted at `cos_theta` from the axis.
    #[inline]
    pub fn falloff(&self, cos_theta: f32) -> f32 {
        let cos_cutoff = self.cutoff.cos();
        if cos_theta <= cos_cutoff {
            return 0.0;
        }
        if cos_theta >= self.beam_width.cos() {
            return 1.0;
        }
        let angle = cos_theta.clamp(-1.0, 1.0).acos();
        ((self.cutoff - angle) / (self.cutoff - self.beam_width).max(1e-9)).clamp(0.0, 1.0)
    }

    /// The light seen from `at`: its one direction, intensity / distance²; `None` outside
    /// the cone (or where the texture is black).
    #[inline]
    pub fn sample_li(&self, at: Vec3) -> Option<LightSample> {
        let to = self.position - at;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        let intensity = self.emitted(-to / distance);
        (intensity.max_element() > 0.0)
            .then(|| LightSample::delta(self.position, to / distance, distance, intensity / d2))
    }

    /// The solid angle of the cutoff cone, `2π (1 − cos cutoff)`, over which
    /// [`SpotLight::sample_emission`] draws uniformly.
    fn cone_solid_angle(&self) -> f32 {
        2.0 * std::f32::consts::PI * (1.0 - self.cutoff.cos())
    }

    /// A ray leaving the light, uniform over the cutoff cone, from two uniform numbers.
    #[inline]
    pub fn sample_emission(&self, (u, v): (f32, f32)) -> EmissionSample {
        let cos_cutoff = self.cutoff.cos();
        let local = uniform_cone(u, v, cos_cutoff);
        let solid_angle = 2.0 * std::f32::consts::PI * (1.0 - cos_cutoff);
        let dir = self.frame.to_world(local);
        self.emission_toward(dir, solid_angle)
    }

    /// A ray leaving the light along `dir`, drawn by another sampler with the density
    /// `1 / solid_angle` (a projection map's).
    #[inline]
    pub fn emission_toward(&self, dir: Vec3, solid_angle: f32) -> EmissionSample {
        EmissionSample::from_point(self.position, dir, self.emitted(dir), solid_angle, true)
    }

    /// The densities of [`SpotLight::sample_emission`] along the unit direction `dir`: a
    /// delta position, uniform over the cone (0 outside it).
    pub fn pdf_emission(&self, dir: Vec3) -> EmissionPdf {
        let inside = dir.dot(self.frame.n) >= self.cutoff.cos();
        EmissionPdf {
            position: 1.0,
            direction: if inside {
                1.0 / self.cone_solid_angle()
            } else {
                0.0
            },
        }
    }

    /// The seed's classic point light this spot shades `point` as (Whitted's Phong model):
    /// the spot's position and intensity, dimmed in its diffuse and specular colours by its
    /// profile toward `point`, no ambient light.
    pub fn classic_at(&self, point: Vec3) -> super::point::PointLight {
        let dir = (point - self.position).normalize_or_zero();
        let f = self.profile(dir);
        super::point::PointLight {
            position: self.position,
            intensity: self.intensity,
            ambient: Rgb::ZERO,
            diffuse: f,
            specular: f,
        }
    }

    /// Emitted flux: `∫ I(ω) dω` over the cone, integrated numerically once here (over the
    /// angle from the axis for the linear falloff alone; over angle and azimuth with a
    /// texture).
    pub fn flux(&self) -> Rgb {
        const STEPS: usize = 256;
        let step = self.cutoff as f64 / STEPS as f64;
        if self.texture.is_none() {
            let mut integral = 0.0f64;
            for i in 0..STEPS {
                let theta = (i as f64 + 0.5) * step;
                integral += self.falloff(theta.cos() as f32) as f64 * theta.sin() * step;
            }
            return self.intensity * (2.0 * std::f64::consts::PI * integral) as f32;
        }
        const AZIMUTHS: usize = 256;
        let (u, v) = (self.frame.s, self.frame.t);
        let d_phi = 2.0 * std::f64::consts::PI / AZIMUTHS as f64;
        let mut sum = glam::DVec3::ZERO;
        for i in 0..STEPS {
            let theta = (i as f64 + 0.5) * step;
            let (sin, cos) = theta.sin_cos();
            for j in 0..AZIMUTHS {
                let phi = (j as f64 + 0.5) * d_phi;
                let dir = (u * (sin * phi.cos()) as f32 + v * (sin * phi.sin()) as f32)
                    + self.frame.n * cos as f32;
                sum += self.profile(dir).as_dvec3() * (sin * step * d_phi);
            }
        }
        self.intensity * sum.as_vec3a()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    #[test]
    fn spot_falloff_is_full_inside_the_beam_and_zero_past_the_cutoff() {
        let spot = SpotLight {
            position: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            intensity: Rgb::ONE,
            cutoff: 20f32.to_radians(),
            beam_width: 15f32.to_radians(),
            texture: None,
        };
        assert_eq!(spot.falloff(10f32.to_radians().cos()), 1.0);
        assert_eq!(spot.falloff(25f32.to_radians().cos()), 0.0);
        let mid = spot.falloff(17.5f32.to_radians().cos());
        assert!((mid - 0.5).abs() < 1e-3, "{mid}");
    }

    #[test]
    fn a_projected_texture_is_looked_up_across_the_cutoff_square_and_scales_the_flux() {
        use crate::texture::{Checkerboard, UvTransform};
        // Mitsuba's checkerboard has colour 0 where the fractional parts of u and v are on
        // the same side of ½. Scaled by 2 in u: toward local (0.3, 0.1, 1) (u ≈ 0.76, v ≈ 0.59)
        // colour 0, toward (−0.3, 0.1, 1) (u ≈ 0.24) colour 1; mirroring v swaps the colours,
        // so over the whole cone the mean of the two.
        let board = Checkerboard::new(
            Rgb::splat(0.2).into(),
            Rgb::splat(0.6).into(),
            UvTransform::from_matrix4([
                [2.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ]),
        );
        let cutoff = 30f32.to_radians();
        let frame = Frame::from_normal(Vec3::Z);
        let mut spot = SpotLight {
            position: Vec3::ZERO,
            frame,
            intensity: Rgb::ONE,
            cutoff,
            beam_width: cutoff,
            texture: None,
        };
        let plain = spot.flux();
        spot.texture = Some(SpotTexture {
            texture: Arc::new(Texture::Checkerboard(board)),
            x: Vec3::X,
            y: Vec3::Y,
        });
        let toward = |x: f32| Vec3::new(x, 0.1, 1.0).normalize();
        assert_eq!(spot.profile(toward(0.3)), Rgb::splat(0.2));
        assert_eq!(spot.profile(toward(-0.3)), Rgb::splat(0.6));
        assert_eq!(spot.emitted(toward(5.0)), Rgb::ZERO, "past the cutoff");
        // The mean of the two colours, 0.4.
        let textured = spot.flux();
        assert!(
            (textured.x / plain.x - 0.4).abs() < 1e-3,
            "{textured} vs {plain}"
        );
    }

    #[test]
    fn spot_flux_matches_the_closed_form_for_a_hard_edge() {
        // With beam width = cutoff the spot is a uniform cone: flux 2πI(1 − cos cutoff).
        let cutoff = 30f32.to_radians();
        let spot = SpotLight {
            position: Vec3::ZERO,
            frame: Frame::from_normal(Vec3::Z),
            intensity: Rgb::ONE,
            cutoff,
            beam_width: cutoff,
            texture: None,
        };
        let exact = 2.0 * PI * (1.0 - cutoff.cos());
        assert!((spot.flux().x - exact).abs() / exact < 1e-2);
    }
}
