//! Surface materials: the closed set of BSDFs a scene can use, and the one place that dispatches
//! the BSDF interface ([`crate::bsdf`]) over them.
//!
//! The physically based materials follow Mitsuba 3's plugins of the same names, so scenes agree
//! with it; the seed's classic model is kept as it is for the Whitted pass and seen by the
//! physically based passes as a diffuse + mirror + refraction mixture. Each kind lives in its own
//! file under `src/bsdf/`.

pub use crate::bsdf::classic::ClassicMaterial;
pub use crate::bsdf::conductor::Conductor;
pub use crate::bsdf::dielectric::{DeltaBranch, Dielectric};
pub use crate::bsdf::diffuse::Diffuse;

use crate::bsdf::{BsdfContext, BsdfSample, Lobes};
use crate::color::{Rgb, luminance};
use crate::geometry::Vec3;

/// How a surface responds to light.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// The seed's classic model (Whitted 1980 with Phong highlights).
    Classic(ClassicMaterial),
    /// Lambertian reflection, BRDF ρ/π.
    Diffuse(Diffuse),
    /// A smooth dielectric interface (glass, water), with exact Fresnel reflectance.
    Dielectric(Dielectric),
    /// A smooth conductor: a mirror, Fresnel-weighted by a complex index or perfect.
    Conductor(Conductor),
}

impl Material {
    /// The kinds of lobes the material has.
    pub fn lobes(&self) -> Lobes {
        match self {
            Material::Classic(m) => m.lobes(),
            Material::Diffuse(d) => d.lobes(),
            Material::Dielectric(d) => d.lobes(),
            Material::Conductor(c) => c.lobes(),
        }
    }

    /// Whether the material is seen from the viewer's side whichever side that is (see
    /// [`crate::bsdf::SurfaceFrame::at`]); otherwise its back side is what lies inside, or
    /// black.
    pub fn two_sided(&self) -> bool {
        match self {
            Material::Classic(m) => !m.is_transparent(),
            Material::Diffuse(d) => d.two_sided,
            Material::Conductor(c) => c.two_sided,
            Material::Dielectric(_) => false,
        }
    }

    /// `f(wo, wi)` in the local frame, without the cosine; zero for delta lobes.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        match self {
            Material::Classic(m) if ctx.mask.contains(Lobes::DIFFUSE_REFLECTION) => m.eval(wo, wi),
            Material::Diffuse(d) if ctx.mask.contains(Lobes::DIFFUSE_REFLECTION) => d.eval(wo, wi),
            _ => Rgb::ZERO,
        }
    }

    /// The density, in solid angle, with which [`Self::sample`] returns `wi` (zero for delta
    /// lobes).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        match self {
            Material::Classic(m) => m.pdf(wo, wi, ctx.mask),
            Material::Diffuse(d) if ctx.mask.contains(Lobes::DIFFUSE_REFLECTION) => d.pdf(wo, wi),
            _ => 0.0,
        }
    }

    /// A direction drawn in proportion (as nearly as the material can) to `f · |cos θi|`:
    /// `u_lobe` chooses among lobes, `u` places the direction in the chosen one.
    #[inline]
    pub fn sample(
        &self,
        wo: Vec3,
        u_lobe: f32,
        u: (f32, f32),
        ctx: BsdfContext,
    ) -> Option<BsdfSample> {
        match self {
            Material::Classic(m) => m.sample(wo, u_lobe, u, ctx.mask, ctx.mode),
            Material::Diffuse(d) if ctx.mask.contains(Lobes::DIFFUSE_REFLECTION) => d.sample(wo, u),
            Material::Dielectric(d) => d.sample(wo, u_lobe, ctx.mask, ctx.mode),
            Material::Conductor(c) if ctx.mask.contains(Lobes::DELTA_REFLECTION) => c.sample(wo),
            _ => None,
        }
    }

    /// Every delta direction with its full weight, for integrators that follow them all at
    /// once (Whitted-style splitting near the camera).
    pub fn delta_branches(&self, wo: Vec3, ctx: BsdfContext) -> [Option<DeltaBranch>; 2] {
        match self {
            Material::Classic(m) => m.branches(wo, ctx.mode),
            Material::Dielectric(d) => d.branches(wo, ctx.mode),
            Material::Conductor(c) => c.branches(wo),
            Material::Diffuse(_) => [None, None],
        }
    }

    /// Whether light arriving here is estimated from photons stored here (and photons are
    /// stored here): the surfaces where a path's "diffuse" vertex can be. Delta-only materials
    /// pass photons on instead. Photons and camera paths must agree on this one test, since it
    /// is what splits the paths between the caustic map and the path tracer.
    pub fn stores_photons(&self) -> bool {
        self.lobes().has_density()
    }

    /// Whether light passes through the surface.
    pub fn is_transmissive(&self) -> bool {
        self.lobes().contains(Lobes::TRANSMISSION)
    }

    /// Whether some lobe passes photons on along a single direction, a delta (or null) one:
    /// what can carry a caustic onward, and so what projection maps aim photons at. (Glossy
    /// surfaces store photons: see [`Self::stores_photons`].)
    pub fn is_specular(&self) -> bool {
        self.lobes().intersects(Lobes::DELTA | Lobes::NULL)
    }

    /// The fraction of light scattered diffusely at normal incidence, for the classic view and
    /// for aiming: the Lambertian albedo (seen from the front).
    pub fn diffuse_albedo(&self) -> Rgb {
        match self {
            Material::Classic(m) => m.albedo(),
            Material::Diffuse(d) => d.reflectance,
            Material::Dielectric(_) | Material::Conductor(_) => Rgb::ZERO,
        }
    }

    /// The material as the classic model sees it at one hit, where the light arrives at
    /// `cos_i = |cos θ|` from the front (`front = true`: the side the outward normal points to)
    /// or the back: itself when it is classic, else its diffuse albedo as colour and its delta
    /// lobes' weights as reflectivity and transparency (Fresnel-weighted for a dielectric), with
    /// no ambient or Phong terms. Lets the seed's photon pass and Whitted shading run over any
    /// scene.
    pub fn as_classic(&self, cos_i: f32, front: bool) -> std::borrow::Cow<'_, ClassicMaterial> {
        if let Material::Classic(m) = self {
            return std::borrow::Cow::Borrowed(m);
        }
        let seen = front || self.two_sided();
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        let wo = Vec3::new(sin_i, 0.0, if seen { cos_i } else { -cos_i });
        let (mut mirror, mut transmit) = (0.0, 0.0);
        for branch in self
            .delta_branches(wo, BsdfContext::IMPORTANCE)
            .iter()
            .flatten()
        {
            let w = luminance(branch.weight).clamp(0.0, 1.0);
            if branch.lobe.contains(Lobes::TRANSMISSION) {
                transmit += w;
            } else {
                mirror += w;
            }
        }
        let eta = match self {
            Material::Dielectric(d) => d.eta(),
            _ => 1.0,
        };
        std::borrow::Cow::Owned(ClassicMaterial {
            color: if seen {
                self.diffuse_albedo()
            } else {
                Rgb::ZERO
            },
            ambient: 0.0,
            diffuse: 1.0,
            specular: 0.0,
            specular_exponent: 1.0,
            reflectivity: mirror.clamp(0.0, 1.0),
            transparency: transmit.clamp(0.0, 1.0),
            refractive_index: eta.max(1.0),
        })
    }

    /// The fraction of light that survives `distance` inside the material (Beer–Lambert;
    /// one for all but absorbing glass).
    #[inline]
    pub fn transmittance(&self, distance: f32) -> Rgb {
        let sigma = self.absorption();
        if sigma.max_element() > 0.0 {
            (-sigma * distance).exp()
        } else {
            Rgb::ONE
        }
    }

    /// Absorption inside the material, per world unit (zero for all but absorbing glass).
    pub fn absorption(&self) -> Rgb {
        match self {
            Material::Dielectric(d) => d.absorption,
            _ => Rgb::ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass() -> Material {
        Material::Dielectric(Dielectric {
            int_ior: 1.5,
            ext_ior: 1.0,
            absorption: Rgb::ZERO,
            specular_reflectance: Rgb::ONE,
            specular_transmittance: Rgb::ONE,
        })
    }

    #[test]
    fn classic_view_of_glass_follows_fresnel() {
        let glass = glass();
        let c = glass.as_classic(1.0, true);
        assert!((c.reflectivity - 0.04).abs() < 1e-5);
        assert!((c.transparency - 0.96).abs() < 1e-5);
        assert!((c.refractive_index - 1.5).abs() < 1e-6);
        assert_eq!(c.color, Rgb::ZERO);
    }

    #[test]
    fn one_sided_surfaces_are_black_from_behind() {
        let d = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5),
            two_sided: false,
        });
        assert_eq!(d.as_classic(1.0, false).color, Rgb::ZERO);
        assert_eq!(d.as_classic(1.0, true).color, Rgb::splat(0.5));
        // In the local frame the back is z < 0: nothing reflects there.
        let below = Vec3::new(0.0, 0.6, -0.8);
        assert_eq!(d.eval(below, Vec3::Z, BsdfContext::RADIANCE), Rgb::ZERO);
        assert!(
            d.sample(below, 0.5, (0.5, 0.5), BsdfContext::RADIANCE)
                .is_none()
        );
        let two = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5),
            two_sided: true,
        });
        assert!(two.two_sided());
        assert_eq!(two.as_classic(1.0, false).color, Rgb::splat(0.5));
    }

    #[test]
    fn photons_are_stored_on_surfaces_with_a_density_only() {
        assert!(!glass().stores_photons());
        assert!(!Material::Conductor(Conductor::mirror(Rgb::ONE)).stores_photons());
        assert!(
            Material::Diffuse(Diffuse {
                reflectance: Rgb::splat(0.5),
                two_sided: false
            })
            .stores_photons()
        );
        let transparent = Material::Classic(ClassicMaterial {
            transparency: 0.7,
            reflectivity: 0.2,
            ..ClassicMaterial::default()
        });
        assert!(!transparent.stores_photons());
        assert!(transparent.is_specular());
    }
}
