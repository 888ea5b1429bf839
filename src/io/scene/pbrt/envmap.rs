//! pbrt-v4's environment maps in caustic's form.
//!
//! pbrt-v4's image `infinite` light is a square *equal-area octahedral* map (Clarberg's mapping,
//! pbrt's `EqualAreaSphereToSquare`): each texel covers the same solid angle, +z at the centre,
//! −z at the corners, looked up at the nearest texel. caustic's environment light is Mitsuba's
//! equirectangular map. The map is resampled once, at load: each texel of a `2N × (N + 1)`
//! equirectangular image (rows on the poles, as caustic reads them) takes the texel of the
//! pbrt map its direction falls in — in the light's own space, so the light's transform is
//! applied exactly and caustic's map needs no rotation of its own.

use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::texture::{Bitmap, BitmapOptions, Channels, TextureError};
use glam::Mat3A;
use std::f32::consts::{FRAC_2_PI, PI, TAU};

/// pbrt-v4's `EqualAreaSphereToSquare`: the point of `[0, 1]²` of the unit direction `d`.
pub fn sphere_to_square(d: Vec3) -> (f32, f32) {
    let (x, y, z) = (d.x.abs(), d.y.abs(), d.z.abs());
    let r = (1.0 - z).max(0.0).sqrt();
    let a = x.max(y);
    let b = if a == 0.0 { 0.0 } else { x.min(y) / a };
    let mut phi = b.atan() * FRAC_2_PI;
    if x < y {
        phi = 1.0 - phi;
    }
    let mut v = phi * r;
    let mut u = r - v;
    if d.z < 0.0 {
        std::mem::swap(&mut u, &mut v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    let (u, v) = (u.copysign(d.x), v.copysign(d.y));
    (0.5 * (u + 1.0), 0.5 * (v + 1.0))
}

/// The equirectangular map (caustic's, in world space) of pbrt's square equal-area `map`
/// placed by the light's `light_from_world` rotation.
pub fn to_equirectangular(map: &Bitmap, light_from_world: Mat3A) -> Result<Bitmap, TextureError> {
    let n = map.width();
    let (w, h) = (2 * n, n + 1);
    let mut texels = Vec::with_capacity(w * h * 3);
    for j in 0..h {
        let theta = PI * j as f32 / (h - 1) as f32;
        for i in 0..w {
            let phi = TAU * (i as f32 + 0.5) / w as f32;
            // caustic's (Mitsuba's) direction of the texel: +y up, u = ½ along +z.
            let (sin_theta, cos_theta) = theta.sin_cos();
            let world = Vec3::new(phi.sin() * sin_theta, cos_theta, -phi.cos() * sin_theta);
            let (s, t) = sphere_to_square((light_from_world * world).normalize());
            // Row 0 of pbrt's image is t = 0.
            let x = ((s * n as f32) as usize).min(n - 1);
            let y = ((t * n as f32) as usize).min(n - 1);
            let c: Rgb = map.texel(x, y);
            texels.extend([c.x, c.y, c.z]);
        }
    }
    Bitmap::from_texels(w, h, Channels::Rgb, texels, &BitmapOptions::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_axes_land_where_pbrt_puts_them() {
        let close = |(a, b): (f32, f32), (c, d): (f32, f32)| {
            assert!(
                (a - c).abs() < 1e-6 && (b - d).abs() < 1e-6,
                "({a}, {b}) vs ({c}, {d})"
            )
        };
        close(sphere_to_square(Vec3::Z), (0.5, 0.5));
        close(sphere_to_square(Vec3::X), (1.0, 0.5));
        close(sphere_to_square(-Vec3::X), (0.0, 0.5));
        close(sphere_to_square(Vec3::Y), (0.5, 1.0));
        // −z is every corner of the square at once (the octahedron's folded apex): which one
        // depends on the signs of its zero x and y.
        let (s, t) = sphere_to_square(-Vec3::Z);
        assert!(
            [s, t]
                .iter()
                .all(|v| v.abs() < 1e-6 || (v - 1.0).abs() < 1e-6),
            "({s}, {t}) is not a corner"
        );
    }

    #[test]
    fn equal_solid_angles_cover_equal_areas() {
        // Directions uniform over the sphere (z uniform, φ uniform) must be uniform over the
        // square: a sixteenth of them in each sixteenth of it, and the upper hemisphere in the
        // inner diamond |2u − 1| + |2v − 1| ≤ 1.
        let n = 400;
        let (mut cell, mut diamond_up, mut up) = (0, 0, 0);
        for i in 0..n {
            let z = -1.0 + 2.0 * (i as f32 + 0.5) / n as f32;
            for k in 0..n {
                let phi = TAU * (k as f32 + 0.37) / n as f32;
                let r = (1.0 - z * z).sqrt();
                let (u, v) = sphere_to_square(Vec3::new(r * phi.cos(), r * phi.sin(), z));
                if (0.5..0.75).contains(&u) && (0.5..0.75).contains(&v) {
                    cell += 1;
                }
                if z > 0.0 {
                    up += 1;
                    if (2.0 * u - 1.0).abs() + (2.0 * v - 1.0).abs() <= 1.0 + 1e-6 {
                        diamond_up += 1;
                    }
                }
            }
        }
        let share = cell as f32 / (n * n) as f32;
        assert!((share - 1.0 / 16.0).abs() < 0.002, "{share}");
        assert_eq!(diamond_up, up);
    }

    #[test]
    fn the_resampled_map_keeps_each_side_of_the_sky() {
        // A map bright on its left half (pbrt's −x side of light space) only.
        let n = 16;
        let mut texels = Vec::new();
        for _y in 0..n {
            for x in 0..n {
                let v = if x < n / 2 { 1.0 } else { 0.0 };
                texels.extend([v, v, v]);
            }
        }
        let map =
            Bitmap::from_texels(n, n, Channels::Rgb, texels, &BitmapOptions::default()).unwrap();
        let env = to_equirectangular(&map, Mat3A::IDENTITY).unwrap();
        let light = crate::light::EnvironmentLight::new(env, 1.0, Mat3A::IDENTITY, false).unwrap();
        assert!(light.radiance(-Vec3::X).x > 0.99);
        assert!(light.radiance(Vec3::X).x < 0.01);
        // Turned half a turn about y, the bright side is +x.
        let turned = to_equirectangular(&map, Mat3A::from_rotation_y(PI)).unwrap();
        let light =
            crate::light::EnvironmentLight::new(turned, 1.0, Mat3A::IDENTITY, false).unwrap();
        assert!(light.radiance(Vec3::X).x > 0.99);
    }
}
