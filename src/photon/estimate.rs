//! Density estimates over gathered photons.

use super::map::{Neighbor, PhotonMap};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::material::ClassicMaterial;
use std::f32::consts::PI;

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
    let photons = map.photons();
    let mut sum = Rgb::ZERO;
    for neighbor in scratch.iter() {
        let photon = &photons[neighbor.index as usize];
        let l = -photon.direction;
        let cos = at.normal.dot(l);
        if cos <= 0.0 {
            continue;
        }
        let h = (l + at.to_viewer).normalize_or_zero();
        let spec = at.normal.dot(h).max(0.0).powf(material.specular_exponent);
        let weight =
            material.color * (material.diffuse * cos) + Rgb::splat(material.specular * spec);
        sum += weight * photon.power;
    }
    sum / (PI * r2)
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
    let photons = map.photons();
    let sum = scratch.iter().fold(Rgb::ZERO, |acc, n| {
        let p = &photons[n.index as usize];
        acc + p.power * normal.dot(-p.direction).max(0.0)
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
    map.k_nearest(position, k, max_radius, scratch);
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
