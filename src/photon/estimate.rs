//! Density estimates over gathered photons.

use super::map::{Neighbor, PhotonMap};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::material::ClassicMaterial;
use std::f32::consts::PI;

/// Photons [`seed_caustic`] shades together.
const CHUNK: usize = 64;

/// The surface and view a caustic estimate is made for.
#[derive(Clone, Copy, Debug)]
pub struct ShadingPoint {
    /// The point on the surface.
    pub position: Vec3,
    /// Unit normal, facing the viewer.
    pub normal: Vec3,
    /// Unit direction towards the viewer.
    pub to_viewer: Vec3,
}

/// The seed's caustic term (after Cheah 1996) over the `k` nearest photons within `max_radius`:
///
/// `c = Σ [kd · max(n·l, 0) · colour + ks · max(n·h, 0)^a] · E_i / (π r²)`
///
/// with `l` the reversed photon direction, `h` the half vector of `l` and the view direction,
/// and `r` the radius of the gather sphere (the distance to the farthest photon gathered when
/// `k` were found, `max_radius` otherwise). Photons arriving from behind the surface are
/// rejected: they belong to another surface or the other side.
pub fn seed_caustic(
    map: &PhotonMap,
    at: &ShadingPoint,
    material: &ClassicMaterial,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
) -> Rgb {
    let Some(r2) = gather(map, at.position, k, max_radius, scratch) else {
        return Rgb::ZERO;
    };
    // In chunks: the cosines first, then every Phong lobe at once (a loop that vectorises),
    // then the sum, in the photons' order.
    let mut sum = Rgb::ZERO;
    let mut cos_light = [0.0f32; CHUNK];
    let mut cos_half = [0.0f32; CHUNK];
    for chunk in scratch.chunks(CHUNK) {
        for (i, neighbor) in chunk.iter().enumerate() {
            let l = -map.direction(neighbor.index);
            let h = (l + at.to_viewer).normalize_or_zero();
            cos_light[i] = at.normal.dot(l);
            cos_half[i] = at.normal.dot(h);
        }
        let spec = &mut cos_half[..chunk.len()];
        material.phong_in_place(spec);
        for ((neighbor, &cos), &spec) in chunk.iter().zip(&cos_light).zip(spec.iter()) {
            if cos <= 0.0 {
                continue;
            }
            let weight =
                material.color * (material.diffuse * cos) + Rgb::splat(material.specular * spec);
            sum += weight * map.power(neighbor.index);
        }
    }
    sum / (PI * r2)
}

/// The two parts of [`seed_caustic`] before the surface's colour multiplies the first: the
/// diffuse light `Σ kd · max(n·l, 0) · E_i / (π r²)` and the Phong light
/// `Σ ks · max(n·h, 0)^a · E_i / (π r²)`, so that a spectral camera pass can multiply the
/// first by the colour's spectrum rather than by its RGB
/// (`seed_caustic = colour · diffuse + phong`, up to rounding).
pub fn seed_caustic_parts(
    map: &PhotonMap,
    at: &ShadingPoint,
    material: &ClassicMaterial,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
) -> (Rgb, Rgb) {
    let Some(r2) = gather(map, at.position, k, max_radius, scratch) else {
        return (Rgb::ZERO, Rgb::ZERO);
    };
    let (mut diffuse, mut phong) = (Rgb::ZERO, Rgb::ZERO);
    for neighbor in scratch.iter() {
        let l = -map.direction(neighbor.index);
        let cos = at.normal.dot(l);
        if cos <= 0.0 {
            continue;
        }
        let h = (l + at.to_viewer).normalize_or_zero();
        let power = map.power(neighbor.index);
        diffuse += power * (material.diffuse * cos);
        phong += power * (material.specular * material.phong(at.normal.dot(h)));
    }
    let area = PI * r2;
    (diffuse / area, phong / area)
}

/// Photon irradiance at a point from the kd-tree, `Σ E_i max(n·l, 0) / (π r²)`: the quantity
/// an illumination map holds, for comparing the two.
pub fn irradiance(
    map: &PhotonMap,
    position: Vec3,
    normal: Vec3,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
) -> Rgb {
    let Some(r2) = gather(map, position, k, max_radius, scratch) else {
        return Rgb::ZERO;
    };
    let sum = scratch.iter().fold(Rgb::ZERO, |acc, n| {
        acc + map.power(n.index) * normal.dot(-map.direction(n.index)).max(0.0)
    });
    sum / (PI * r2)
}

/// Gathers the `k` nearest photons into `scratch` and returns the squared radius of the gather
/// disc: the farthest photon's distance when `k` were found, `max_radius` otherwise. `None`
/// when nothing was found.
fn gather(
    map: &PhotonMap,
    position: Vec3,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
) -> Option<f32> {
    map.k_nearest_unordered(position, k, max_radius, scratch);
    if scratch.is_empty() {
        return None;
    }
    let r2 = if scratch.len() == k {
        scratch
            .iter()
            .fold(0.0f32, |m, n| m.max(n.distance_squared))
    } else {
        max_radius * max_radius
    };
    (r2 > 0.0).then_some(r2)
}

/// Simpson's kernel `K(d) = 3/(π r²) · (1 − d²/r²)²`, normalised so that it integrates to one
/// over the disc of radius `r` (Silverman 1986; Mitsuba 0.6's photon map uses it). Smoother than
/// a box, so caustic edges blur less than their noise.
#[inline]
pub fn simpson_kernel(distance_squared: f32, radius_squared: f32) -> f32 {
    let x = 1.0 - distance_squared / radius_squared;
    if x <= 0.0 {
        0.0
    } else {
        3.0 / (PI * radius_squared) * x * x
    }
}

/// The reflected radiance a Lambertian surface of albedo `albedo` sends towards the viewer,
/// estimated from the photons near `position` (see [`reflected_radiance`]).
pub fn radiance(
    map: &PhotonMap,
    position: Vec3,
    normal: Vec3,
    albedo: Rgb,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
) -> Rgb {
    let brdf = albedo * (1.0 / PI);
    reflected_radiance(map, position, normal, k, max_radius, scratch, |_| brdf)
}

/// The radiance a surface with BSDF `f(wi)` (towards the viewer, for light arriving from the
/// world direction `wi`) reflects, estimated from the photons near `position`:
/// `L = Σ f(wi_p) Φ_p K(d_p)` over the `k` nearest within `max_radius`, with Simpson's kernel
/// and the gather radius `r` of `gather`. Photons that arrived from behind the surface
/// (`direction · normal ≥ 0`, with `normal` facing the viewer) are rejected: they lit the other
/// side, or another surface.
pub fn reflected_radiance(
    map: &PhotonMap,
    position: Vec3,
    normal: Vec3,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<Neighbor>,
    f: impl Fn(Vec3) -> Rgb,
) -> Rgb {
    let Some(r2) = gather(map, position, k, max_radius, scratch) else {
        return Rgb::ZERO;
    };
    let mut sum = Rgb::ZERO;
    for n in scratch.iter() {
        let direction = map.direction(n.index);
        if direction.dot(normal) >= 0.0 {
            continue;
        }
        sum += f(-direction) * map.power(n.index) * simpson_kernel(n.distance_squared, r2);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::Photon;

    #[test]
    fn the_caustic_parts_add_up_to_the_seeds_caustic() {
        let mut photons = Vec::new();
        for i in 0..400u32 {
            let a = i as f32 * 0.37;
            photons.push(Photon {
                position: Vec3::new(a.cos() * 0.3, 0.0, a.sin() * 0.3) * (i as f32 / 400.0),
                direction: Vec3::new(a.sin() * 0.5, -1.0, 0.2).normalize(),
                power: Rgb::new(1.0, 0.5 + (i % 3) as f32 * 0.2, 0.25),
            });
        }
        let map = PhotonMap::build(photons);
        let material = ClassicMaterial {
            color: Rgb::new(0.9, 0.4, 0.2),
            diffuse: 0.7,
            specular: 0.3,
            specular_exponent: 12.0,
            ..ClassicMaterial::default()
        };
        let at = ShadingPoint {
            position: Vec3::ZERO,
            normal: Vec3::Y,
            to_viewer: Vec3::new(0.3, 1.0, 0.1).normalize(),
        };
        let mut scratch = Vec::new();
        let whole = seed_caustic(&map, &at, &material, 50, 1.0, &mut scratch);
        let (diffuse, phong) = seed_caustic_parts(&map, &at, &material, 50, 1.0, &mut scratch);
        let sum = material.color * diffuse + phong;
        assert!(whole.max_element() > 0.0 && phong.max_element() > 0.0);
        assert!(
            (sum - whole).abs().max_element() < 1e-5 * whole.max_element(),
            "{sum} {whole}"
        );
    }

    #[test]
    fn simpson_kernel_integrates_to_one_over_its_disc() {
        let r2 = 0.7f32;
        let r = r2.sqrt();
        let steps = 400;
        let mut integral = 0.0f64;
        for i in 0..steps {
            let d = (i as f32 + 0.5) / steps as f32 * r;
            let ring = 2.0 * PI * d * (r / steps as f32);
            integral += (simpson_kernel(d * d, r2) * ring) as f64;
        }
        assert!((integral - 1.0).abs() < 1e-3, "{integral}");
        assert_eq!(simpson_kernel(r2 * 1.01, r2), 0.0);
    }

    #[test]
    fn radiance_of_a_uniform_photon_field_is_albedo_times_irradiance_over_pi() {
        // Photons on a grid over the plane y = 0 with irradiance E = 1 (power per unit area):
        // a Lambertian surface of albedo 0.5 reflects L = 0.5 / π.
        let spacing = 0.02f32;
        let mut photons = Vec::new();
        for i in -100..=100 {
            for j in -100..=100 {
                photons.push(Photon {
                    position: Vec3::new(i as f32 * spacing, 0.0, j as f32 * spacing),
                    direction: Vec3::new(0.3, -1.0, 0.0).normalize(),
                    power: Rgb::splat(spacing * spacing),
                });
            }
        }
        // A few from behind, which must be ignored.
        for i in 0..50 {
            photons.push(Photon {
                position: Vec3::new(i as f32 * 0.001, 0.0, 0.0),
                direction: Vec3::Y,
                power: Rgb::splat(100.0),
            });
        }
        let map = PhotonMap::build(photons);
        let mut scratch = Vec::new();
        let l = radiance(
            &map,
            Vec3::ZERO,
            Vec3::Y,
            Rgb::splat(0.5),
            400,
            1.0,
            &mut scratch,
        );
        let expected = 0.5 / PI;
        assert!(
            (l.x - expected).abs() / expected < 0.05,
            "{l:?} vs {expected}"
        );
    }
}
