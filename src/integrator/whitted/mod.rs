//! The seed's camera pass: Whitted ray tracing with Phong shading and the photon caustic.
//!
//! At every hit, per light: ambient, plus diffuse and Phong specular when the shadow ray
//! reaches the light; then `reflectivity` times the mirrored ray and `transparency` times the
//! refracted one (the mirrored one under total internal reflection), recursively up to
//! `max_depth` (Whitted 1980: `I = I_a + k_d Σ (N·L) + k_s S + k_t T`); on non-transparent
//! surfaces, plus the caustic term of the seed's formula over the nearest photons.
//!
//! Shadow rays are blocked by transparent objects too: the light that passes through glass is
//! what the caustic photons carry, and counting it again in the direct term would count it
//! twice.

use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::material::{ClassicMaterial, Material};
use crate::optics::{reflect, refract};
use crate::photon::estimate::{ShadingPoint, seed_caustic};
use crate::photon::illumination::IlluminationMap;
use crate::photon::map::{Neighbor, PhotonMap};
use crate::scene::{CausticLookup, Scene, SceneHit};
use std::borrow::Cow;

mod passes;
mod spectral;
pub use passes::render;

/// Contributions below this weight are not traced further.
const MIN_WEIGHT: f32 = 1e-3;

/// Where the caustic is read from.
pub struct Caustics<'a> {
    /// The kd-tree over all stored photons.
    pub map: &'a PhotonMap,
    /// Illumination maps, indexed like [`Scene::objects`] (`None` where the object has none).
    pub illumination: &'a [Option<IlluminationMap>],
}

/// A camera ray's hit as the classic model shades it, in the RGB and the spectral pass alike.
struct ClassicHit<'s> {
    /// The hit and the object it is on.
    found: SceneHit<'s>,
    /// The object's material.
    material: &'s Material,
    /// That material as the classic model sees it from this ray.
    classic: Cow<'s, ClassicMaterial>,
    /// Whether the ray arrives on the side the geometric normal points to.
    entering: bool,
    /// The point, its normal turned to face the viewer, and the direction to the viewer.
    at: ShadingPoint,
}

impl<'s> ClassicHit<'s> {
    /// Where `ray` first meets the scene (`None`: nowhere).
    fn of(scene: &'s Scene, ray: &Ray) -> Option<Self> {
        let found = scene.intersect(ray, f32::INFINITY)?;
        let hit = found.hit;
        let entering = ray.dir.dot(hit.normal) < 0.0;
        let material = scene.material_of(found.object);
        let classic = material.as_classic(ray.dir.dot(hit.normal).abs(), entering);
        // Shading normal faces the viewer.
        let normal = if entering { hit.normal } else { -hit.normal };
        let at = ShadingPoint {
            position: hit.point,
            normal,
            to_viewer: -ray.dir,
        };
        Some(Self {
            found,
            material,
            classic,
            entering,
            at,
        })
    }
}

/// The Whitted camera pass over one scene.
pub struct Whitted<'a> {
    scene: &'a Scene,
    caustics: Caustics<'a>,
}

impl<'a> Whitted<'a> {
    /// Prepares the pass.
    pub fn new(scene: &'a Scene, caustics: Caustics<'a>) -> Self {
        Self { scene, caustics }
    }

    /// Radiance along a camera ray. `scratch` is reused between calls to avoid allocation.
    pub fn radiance(&self, ray: &Ray, scratch: &mut Vec<Neighbor>) -> Rgb {
        if self.scene.settings.no_radiance {
            // Paths of no segment (Mitsuba's `max_depth` 0): nothing reaches the camera.
            return Rgb::ZERO;
        }
        self.trace(ray, 0, 1.0, scratch)
    }

    fn trace(&self, ray: &Ray, depth: u32, weight: f32, scratch: &mut Vec<Neighbor>) -> Rgb {
        let scene = self.scene;
        let Some(shaded) = ClassicHit::of(scene, ray) else {
            return scene.background;
        };
        let (hit, m, entering) = (shaded.found.hit, &*shaded.classic, shaded.entering);
        let (normal, to_viewer) = (shaded.at.normal, shaded.at.to_viewer);

        let mut color = self.local(hit.point, normal, to_viewer, m);

        if !m.is_transparent() {
            let object = shaded.found.object_index;
            color += scene.settings.caustic_scale * self.caustic(object, &shaded.at, m, scratch);
        }

        if depth + 1 >= scene.settings.max_depth {
            return color;
        }
        if m.is_reflective() && weight * m.reflectivity > MIN_WEIGHT {
            let dir = reflect(ray.dir, normal);
            let r = Ray::spawn(hit.point, hit.normal, dir);
            color += m.reflectivity * self.trace(&r, depth + 1, weight * m.reflectivity, scratch);
        }
        if m.is_transparent() && weight * m.transparency > MIN_WEIGHT {
            let (n1, n2) = if entering {
                (1.0, m.refractive_index)
            } else {
                (m.refractive_index, 1.0)
            };
            let dir =
                refract(ray.dir, hit.normal, n1, n2).unwrap_or_else(|| reflect(ray.dir, normal));
            let r = Ray::spawn(hit.point, hit.normal, dir);
            color += m.transparency * self.trace(&r, depth + 1, weight * m.transparency, scratch);
        }
        color
    }

    /// Ambient, diffuse and Phong specular light from every light, with shadows.
    fn local(&self, point: Vec3, normal: Vec3, to_viewer: Vec3, m: &ClassicMaterial) -> Rgb {
        let mut color = Rgb::ZERO;
        for light in &self.scene.lights {
            // Spot lights shade like point lights dimmed by their profile; the other kinds
            // reach the classic model only through their photons.
            let Some(light) = light.classic_at(point) else {
                continue;
            };
            color += light.ambient * m.color * m.ambient;
            let to_light = light.position - point;
            let cos = normal.dot(to_light);
            if cos <= 0.0 {
                continue;
            }
            let (shadow, dist) = Ray::spawn_to(point, normal, light.position);
            if self.scene.occluded(&shadow, dist) {
                continue;
            }
            let l = shadow.dir;
            let diffuse = light.diffuse * m.color * (m.diffuse * normal.dot(l));
            let r = reflect(-l, normal);
            let spec = m.phong(r.dot(to_viewer));
            color += diffuse + light.specular * (m.specular * spec);
        }
        color
    }

    /// The illumination map the caustic of object `object_index` is read from: its own, where
    /// the scene looks caustics up in illumination maps and the object has one.
    fn illumination_map(&self, object_index: usize) -> Option<&IlluminationMap> {
        if self.scene.settings.caustic_lookup != CausticLookup::IlluminationMap {
            return None;
        }
        self.caustics.illumination.get(object_index)?.as_ref()
    }

    /// The caustic term at a non-transparent surface point.
    fn caustic(
        &self,
        object_index: usize,
        at: &ShadingPoint,
        m: &ClassicMaterial,
        scratch: &mut Vec<Neighbor>,
    ) -> Rgb {
        if let Some(map) = self.illumination_map(object_index) {
            return m.color * m.diffuse * map.irradiance(at.position);
        }
        let settings = &self.scene.settings;
        seed_caustic(
            self.caustics.map,
            at,
            m,
            settings.gather_count,
            settings.gather_radius,
            scratch,
        )
    }
}
