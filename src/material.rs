//! Surface materials: the closed set of BSDFs a scene can use, and the one place that dispatches
//! the BSDF interface ([`crate::bsdf`]) over them.
//!
//! The physically based materials follow Mitsuba 3's plugins of the same names, so scenes agree
//! with it; the seed's classic model is kept as it is for the Whitted pass and seen by the
//! physically based passes as a diffuse + mirror + refraction mixture. Each kind lives in its own
//! file under `src/bsdf/`.
//!
//! The composites — blend, mask, two-sided, normal and bump map — hold materials of this set
//! and are in it: one recursive type. Each is generic over the interface it asks of what it
//! holds ([`Bsdf`], beside the BSDF vocabulary in `bsdf/mod.rs`), and this file names each at
//! `Material` ([`Blend`] is `bsdf::blend::Blend<Material>`, and so on), so that the imports
//! run one way: this file imports the composites, they import only the interface (see
//! [`Bsdf`] for why not one file of all seven).

pub use crate::bsdf::classic::ClassicMaterial;
pub use crate::bsdf::conductor::Conductor;
pub use crate::bsdf::dielectric::Dielectric;
pub use crate::bsdf::diffuse::Diffuse;
pub use crate::bsdf::microfacet::{Microfacet, MicrofacetKind};
pub use crate::bsdf::null::Null;
pub use crate::bsdf::perturbed::PerturbOptions;
pub use crate::bsdf::plastic::Plastic;
pub use crate::bsdf::principled::{Principled, PrincipledParts};
pub use crate::bsdf::principled_thin::{PrincipledThin, ThinParts, ThinSamplingRates};
pub use crate::bsdf::rough_conductor::RoughConductor;
pub use crate::bsdf::rough_dielectric::RoughDielectric;
pub use crate::bsdf::rough_plastic::RoughPlastic;
pub use crate::bsdf::thin_dielectric::ThinDielectric;
pub use crate::bsdf::{DeltaBranch, DeltaBranches};

use crate::bsdf::{Bsdf, BsdfContext, BsdfSample, ClassicParts, Lobes, Uniforms, flip_side};
use crate::color::{Rgb, luminance};
use crate::geometry::Vec3;
use crate::plugin::{Format, Nested, Properties, Read};

/// A weighted blend of two materials ([`crate::bsdf::blend`]).
pub type Blend = crate::bsdf::blend::Blend<Material>;
/// An opacity mask over a material ([`crate::bsdf::mask`]).
pub type Mask = crate::bsdf::mask::Mask<Material>;
/// Different materials on the front and the back ([`crate::bsdf::two_sided`]).
pub type TwoSided = crate::bsdf::two_sided::TwoSided<Material>;
/// A material under a normal map ([`crate::bsdf::normal_map`]).
pub type NormalMap = crate::bsdf::normal_map::NormalMap<Material>;
/// A material under a bump map ([`crate::bsdf::bump_map`]).
pub type BumpMap = crate::bsdf::bump_map::BumpMap<Material>;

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
    /// A rough conductor (microfacet metal).
    RoughConductor(RoughConductor),
    /// A rough dielectric interface (frosted glass).
    RoughDielectric(RoughDielectric),
    /// A diffuse base under a smooth dielectric coating.
    Plastic(Plastic),
    /// A diffuse base under a rough dielectric coating.
    RoughPlastic(Box<RoughPlastic>),
    /// A thin dielectric sheet (window pane): reflection and straight-through transmission.
    ThinDielectric(ThinDielectric),
    /// Mitsuba's principled (Disney) BSDF.
    Principled(Box<Principled>),
    /// Mitsuba's thin principled BSDF: a sheet of no thickness that reflects and transmits
    /// diffusely and glossily.
    PrincipledThin(Box<PrincipledThin>),
    /// A weighted blend of two materials.
    Blend(Box<Blend>),
    /// An opacity mask over a material.
    Mask(Box<Mask>),
    /// Different materials on the front and the back.
    TwoSided(Box<TwoSided>),
    /// A material whose shading normal a normal map bends.
    NormalMap(Box<NormalMap>),
    /// A material whose shading normal a bump map (a height field) bends.
    BumpMap(Box<BumpMap>),
    /// No scattering at all: light crosses it unchanged (a medium's index-matched boundary).
    Null(Null),
}

impl Material {
    /// The kinds of lobes the material has.
    pub fn lobes(&self) -> Lobes {
        match self {
            Material::Classic(m) => m.lobes(),
            Material::Diffuse(d) => d.lobes(),
            Material::Dielectric(d) => d.lobes(),
            Material::Conductor(c) => c.lobes(),
            Material::RoughConductor(c) => c.lobes(),
            Material::RoughDielectric(d) => d.lobes(),
            Material::Plastic(p) => p.lobes(),
            Material::RoughPlastic(p) => p.lobes(),
            Material::ThinDielectric(t) => t.lobes(),
            Material::Principled(p) => p.lobes(),
            Material::PrincipledThin(p) => p.lobes(),
            Material::Blend(b) => b.first.lobes() | b.second.lobes(),
            Material::Mask(m) => m.material.lobes() | Lobes::PASS_THROUGH,
            Material::Null(_) => Lobes::PASS_THROUGH,
            Material::TwoSided(t) => t.front.lobes() | t.back.lobes(),
            Material::NormalMap(m) => m.material.lobes(),
            Material::BumpMap(m) => m.material.lobes(),
        }
    }

    /// Whether the material is seen from the viewer's side whichever side that is (see
    /// [`crate::bsdf::SurfaceFrame::at`]); otherwise its back side is what lies inside, or
    /// black. A blend or mask is two-sided when a material in it is; the one-sided ones in it
    /// then see the back as their back ([`BsdfContext::back_side`]).
    pub fn two_sided(&self) -> bool {
        match self {
            Material::Classic(m) => !m.is_transparent(),
            Material::Diffuse(d) => d.two_sided,
            Material::Conductor(c) => c.two_sided,
            Material::Null(_) => true,
            Material::TwoSided(_) => true,
            Material::Blend(b) => b.first.two_sided() || b.second.two_sided(),
            Material::Mask(m) => m.material.two_sided(),
            Material::NormalMap(m) => m.material.two_sided(),
            Material::BumpMap(m) => m.material.two_sided(),
            Material::Dielectric(_)
            | Material::RoughConductor(_)
            | Material::RoughDielectric(_)
            | Material::Plastic(_)
            | Material::RoughPlastic(_)
            | Material::ThinDielectric(_)
            | Material::Principled(_)
            | Material::PrincipledThin(_) => false,
        }
    }

    /// Whether the material needs the hit's texture coordinates and tangents to be evaluated:
    /// a textured parameter, an anisotropic roughness (which runs along the tangents) or a
    /// normal or bump map (given in the tangents' frame). The
    /// frame then follows `dpdu` as Mitsuba's does ([`crate::bsdf::SurfaceFrame::for_material`]).
    pub fn needs_surface(&self) -> bool {
        match self {
            Material::Classic(_) => false,
            Material::Diffuse(d) => d.reflectance.is_textured(),
            Material::Dielectric(d) => {
                d.specular_reflectance.is_textured() || d.specular_transmittance.is_textured()
            }
            Material::Conductor(c) => {
                c.reflectance.is_textured()
                    || c.complex_ior
                        .as_ref()
                        .is_some_and(|(e, k)| e.is_textured() || k.is_textured())
            }
            Material::RoughConductor(c) => {
                c.distribution.is_textured()
                    || c.distribution.is_anisotropic()
                    || c.eta.is_textured()
                    || c.k.is_textured()
                    || c.specular_reflectance.is_textured()
            }
            Material::RoughDielectric(d) => {
                d.distribution.is_textured()
                    || d.distribution.is_anisotropic()
                    || d.specular_reflectance.is_textured()
                    || d.specular_transmittance.is_textured()
            }
            Material::Plastic(p) => {
                p.diffuse_reflectance.is_textured() || p.specular_reflectance.is_textured()
            }
            Material::RoughPlastic(p) => {
                p.diffuse_reflectance.is_textured() || p.specular_reflectance.is_textured()
            }
            Material::ThinDielectric(t) => {
                t.specular_reflectance.is_textured() || t.specular_transmittance.is_textured()
            }
            Material::Principled(p) => p.is_textured() || p.has.anisotropic,
            Material::PrincipledThin(p) => p.is_textured() || p.has.anisotropic,
            Material::Blend(b) => {
                b.weight.is_textured() || b.first.needs_surface() || b.second.needs_surface()
            }
            Material::Null(_) => false,
            Material::Mask(m) => m.opacity.is_textured() || m.material.needs_surface(),
            Material::TwoSided(t) => t.front.needs_surface() || t.back.needs_surface(),
            Material::NormalMap(_) | Material::BumpMap(_) => true,
        }
    }

    /// Whether a one-sided material is asked from the back of a two-sided frame, in which case
    /// its directions are turned back to its own frame first.
    #[inline]
    fn seen_from_back(&self, ctx: BsdfContext) -> bool {
        ctx.back_side && !self.two_sided()
    }

    /// `f(wo, wi)` in the local frame, without the cosine; zero for delta lobes.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        if self.seen_from_back(ctx) {
            return self.eval(flip_side(wo), flip_side(wi), ctx.front());
        }
        let mask = ctx.mask;
        match self {
            Material::Classic(m) if mask.contains(Lobes::DIFFUSE_REFLECTION) => m.eval(wo, wi),
            Material::Diffuse(d) if mask.contains(Lobes::DIFFUSE_REFLECTION) => {
                d.eval(wo, wi, ctx.at)
            }
            Material::RoughConductor(c) if mask.contains(Lobes::GLOSSY_REFLECTION) => {
                c.eval(wo, wi, ctx.at)
            }
            Material::RoughDielectric(d) => d.eval(wo, wi, mask, ctx.mode, ctx.at),
            Material::Plastic(p) if mask.contains(Lobes::DIFFUSE_REFLECTION) => {
                p.eval(wo, wi, ctx.at)
            }
            Material::RoughPlastic(p) => p.eval(wo, wi, mask, ctx.at),
            Material::Principled(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.eval(wo, wi, ctx.mode, ctx.at)
            }
            Material::PrincipledThin(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.eval(wo, wi, ctx.at)
            }
            Material::Blend(b) => b.eval(wo, wi, ctx),
            Material::Null(_) => Rgb::ZERO,
            Material::Mask(m) => m.eval(wo, wi, ctx),
            Material::TwoSided(t) => {
                let (side, ctx) = t.side(ctx);
                side.eval(wo, wi, ctx)
            }
            Material::NormalMap(m) => m.perturbed(wo, ctx).eval(wo, wi, ctx),
            Material::BumpMap(m) => m.perturbed(wo, ctx).eval(wo, wi, ctx),
            _ => Rgb::ZERO,
        }
    }

    /// The density, in solid angle, with which [`Self::sample`] returns `wi` (zero for delta
    /// lobes).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        if self.seen_from_back(ctx) {
            return self.pdf(flip_side(wo), flip_side(wi), ctx.front());
        }
        let mask = ctx.mask;
        match self {
            Material::Classic(m) => m.pdf(wo, wi, mask),
            Material::Diffuse(d) if mask.contains(Lobes::DIFFUSE_REFLECTION) => d.pdf(wo, wi),
            Material::RoughConductor(c) if mask.contains(Lobes::GLOSSY_REFLECTION) => {
                c.pdf(wo, wi, ctx.at)
            }
            Material::RoughDielectric(d) => d.pdf(wo, wi, mask, ctx.at),
            Material::Plastic(p) => p.pdf(wo, wi, mask),
            Material::RoughPlastic(p) => p.pdf(wo, wi, mask),
            Material::Principled(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.pdf(wo, wi, ctx.at)
            }
            Material::PrincipledThin(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.pdf(wo, wi, ctx.at)
            }
            Material::Blend(b) => b.pdf(wo, wi, ctx),
            Material::Null(_) => 0.0,
            Material::Mask(m) => m.pdf(wo, wi, ctx),
            Material::TwoSided(t) => {
                let (side, ctx) = t.side(ctx);
                side.pdf(wo, wi, ctx)
            }
            Material::NormalMap(m) => m.perturbed(wo, ctx).pdf(wo, wi, ctx),
            Material::BumpMap(m) => m.perturbed(wo, ctx).pdf(wo, wi, ctx),
            _ => 0.0,
        }
    }

    /// A direction drawn in proportion (as nearly as the material can) to `f · |cos θi|`:
    /// `u.lobe` chooses among lobes, `u.dir` places the direction in the chosen one.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        if self.seen_from_back(ctx) {
            let mut s = self.sample(flip_side(wo), u, ctx.front())?;
            s.wi = flip_side(s.wi);
            return Some(s);
        }
        let mask = ctx.mask;
        match self {
            Material::Classic(m) => m.sample(wo, u, mask, ctx.mode),
            Material::Diffuse(d) if mask.contains(Lobes::DIFFUSE_REFLECTION) => {
                d.sample(wo, u.dir, ctx.at)
            }
            Material::Dielectric(d) => d.sample(wo, u.lobe, mask, ctx.mode, ctx.at),
            Material::Conductor(c) if mask.contains(Lobes::DELTA_REFLECTION) => {
                c.sample(wo, ctx.at)
            }
            Material::RoughConductor(c) if mask.contains(Lobes::GLOSSY_REFLECTION) => {
                c.sample(wo, u.dir, ctx.at)
            }
            Material::RoughDielectric(d) => d.sample(wo, u, mask, ctx.mode, ctx.at),
            Material::Plastic(p) => p.sample(wo, u, mask, ctx.at),
            Material::RoughPlastic(p) => p.sample(wo, u, mask, ctx.at),
            Material::ThinDielectric(t) => t.sample(wo, u.lobe, mask, ctx.at),
            Material::Principled(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.sample(wo, u, ctx.mode, ctx.at)
            }
            Material::PrincipledThin(p) if mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY) => {
                p.sample(wo, u, ctx.at)
            }
            Material::Blend(b) => b.sample(wo, u, ctx),
            Material::Null(n) => n.sample(wo, ctx),
            Material::Mask(m) => m.sample(wo, u, ctx),
            Material::TwoSided(t) => {
                let (side, ctx) = t.side(ctx);
                side.sample(wo, u, ctx)
            }
            Material::NormalMap(m) => m.perturbed(wo, ctx).sample(wo, u, ctx),
            Material::BumpMap(m) => m.perturbed(wo, ctx).sample(wo, u, ctx),
            _ => None,
        }
    }

    /// Every delta direction with its full weight, for integrators that follow them all at
    /// once (Whitted-style splitting near the camera). The mask of `ctx` is not consulted:
    /// these are the delta lobes.
    pub fn delta_branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches {
        if self.seen_from_back(ctx) {
            let mut out = DeltaBranches::new();
            out.extend_scaled(
                &self.delta_branches(flip_side(wo), ctx.front()),
                1.0,
                flip_side,
            );
            return out;
        }
        let pair = match self {
            Material::Classic(m) => m.branches(wo, ctx.mode),
            Material::Dielectric(d) => d.branches(wo, ctx.mode, ctx.at),
            Material::Conductor(c) => c.branches(wo, ctx.at),
            Material::ThinDielectric(t) => t.branches(wo, ctx.at),
            Material::Plastic(p) => [p.branch(wo, ctx.at), None],
            Material::Blend(b) => return b.branches(wo, ctx),
            Material::Null(n) => return n.branches(wo),
            Material::Mask(m) => return m.branches(wo, ctx),
            Material::TwoSided(t) => {
                let (side, ctx) = t.side(ctx);
                return side.delta_branches(wo, ctx);
            }
            Material::NormalMap(m) => return m.perturbed(wo, ctx).delta_branches(wo, ctx),
            Material::BumpMap(m) => return m.perturbed(wo, ctx).delta_branches(wo, ctx),
            Material::Diffuse(_)
            | Material::RoughConductor(_)
            | Material::RoughDielectric(_)
            | Material::RoughPlastic(_)
            | Material::Principled(_)
            | Material::PrincipledThin(_) => [None, None],
        };
        pair.into_iter().flatten().collect()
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

    /// How the indices of the material's refraction vary with wavelength, for a spectral render:
    /// its own for a dielectric (smooth, rough or thin) or a classic material, the first found
    /// for a material made of others; `None` where the indices are constant.
    pub fn dispersion(&self) -> Option<&std::sync::Arc<crate::spectrum::ior::Dispersion>> {
        match self {
            Material::Classic(m) => m.dispersion.as_ref(),
            Material::Dielectric(d) => d.dispersion.as_ref(),
            Material::RoughDielectric(d) => d.dispersion.as_ref(),
            Material::ThinDielectric(d) => d.dispersion.as_ref(),
            Material::Blend(b) => b.first.dispersion().or_else(|| b.second.dispersion()),
            Material::Mask(m) => m.material.dispersion(),
            Material::TwoSided(t) => t.front.dispersion().or_else(|| t.back.dispersion()),
            Material::NormalMap(m) => m.material.dispersion(),
            Material::BumpMap(m) => m.material.dispersion(),
            Material::Diffuse(_)
            | Material::Conductor(_)
            | Material::RoughConductor(_)
            | Material::Plastic(_)
            | Material::RoughPlastic(_)
            | Material::Principled(_)
            | Material::PrincipledThin(_)
            | Material::Null(_) => None,
        }
    }

    /// The material as it scatters light of wavelength `lambda` nm: a copy with its dispersive
    /// indices taken there (nested materials likewise), or `None` where no index varies. A
    /// spectral integrator that carries one wavelength through a dispersive surface samples and
    /// evaluates this copy, so that every technique sees the same interface (docs/spectral.md).
    pub fn at_wavelength(&self, lambda: f32) -> Option<Material> {
        let d = self.dispersion()?;
        let nested = |m: &Material| m.at_wavelength(lambda).unwrap_or_else(|| m.clone());
        let mut out = self.clone();
        match &mut out {
            Material::Classic(m) => m.refractive_index = d.eta(lambda).max(1.0),
            Material::Dielectric(m) => {
                m.int_ior = d.int.at(lambda);
                m.ext_ior = d.ext.at(lambda);
            }
            Material::RoughDielectric(m) => m.eta = d.eta(lambda),
            Material::ThinDielectric(m) => m.eta = d.eta(lambda),
            Material::Blend(b) => {
                b.first = nested(&b.first);
                b.second = nested(&b.second);
            }
            Material::Mask(m) => m.material = nested(&m.material),
            Material::TwoSided(t) => {
                t.front = nested(&t.front);
                t.back = nested(&t.back);
            }
            Material::NormalMap(m) => m.material = nested(&m.material),
            Material::BumpMap(m) => m.material = nested(&m.material),
            Material::Diffuse(_)
            | Material::Conductor(_)
            | Material::RoughConductor(_)
            | Material::Plastic(_)
            | Material::RoughPlastic(_)
            | Material::Principled(_)
            | Material::PrincipledThin(_)
            | Material::Null(_) => return None,
        }
        Some(out)
    }

    /// The fraction of light scattered diffusely at normal incidence, for the classic view and
    /// for aiming: the Lambertian albedo (seen from the front).
    pub fn diffuse_albedo(&self) -> Rgb {
        self.classic_parts(1.0, true).color
    }

    /// How the classic model sees the material where light arrives at `cos_i` from the front
    /// or the back: the smooth limit of a rough lobe, the diffuse part's albedo as colour.
    fn classic_parts(&self, cos_i: f32, front: bool) -> ClassicParts {
        let seen = front || self.two_sided();
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        let wo = Vec3::new(sin_i, 0.0, if seen { cos_i } else { -cos_i });
        let from_branches = |color: Rgb, eta: f32| self.delta_parts(wo, seen, color, eta);
        match self {
            Material::Classic(m) => ClassicParts {
                color: m.albedo(),
                mirror: m.reflectivity,
                transmit: m.transparency,
                eta: m.refractive_index,
            },
            Material::Diffuse(d) => from_branches(d.reflectance.mean(), 1.0),
            Material::Conductor(_) => from_branches(Rgb::ZERO, 1.0),
            Material::Dielectric(d) => from_branches(Rgb::ZERO, d.eta()),
            Material::ThinDielectric(_) => from_branches(Rgb::ZERO, 1.0),
            Material::Plastic(p) => from_branches(p.diffuse_reflectance.mean(), 1.0),
            Material::RoughConductor(c) if front => c.classic_parts(cos_i),
            Material::RoughConductor(_) => ClassicParts::NONE,
            Material::RoughDielectric(d) => d.classic_parts(wo.z),
            Material::RoughPlastic(p) if front => p.classic_parts(cos_i),
            Material::RoughPlastic(_) => ClassicParts::NONE,
            Material::Principled(p) => p.classic_parts(wo.z, front),
            Material::PrincipledThin(p) => p.classic_parts(cos_i),
            Material::Blend(b) => ClassicParts::blend(
                b.first.classic_parts(cos_i, front),
                b.second.classic_parts(cos_i, front),
                b.weight.mean().clamp(0.0, 1.0),
            ),
            Material::Null(_) => ClassicParts {
                color: Rgb::ZERO,
                mirror: 0.0,
                transmit: 1.0,
                eta: 1.0,
            },
            Material::Mask(m) => m
                .material
                .classic_parts(cos_i, front)
                .masked(m.opacity.mean().clamp(0.0, 1.0)),
            Material::TwoSided(t) => {
                if front {
                    t.front.classic_parts(cos_i, true)
                } else {
                    t.back.classic_parts(cos_i, true)
                }
            }
            // The classic view has no shading normal to bend: the material under the map.
            Material::NormalMap(m) => m.material.classic_parts(cos_i, front),
            Material::BumpMap(m) => m.material.classic_parts(cos_i, front),
        }
    }

    /// The classic view of a material whose smooth limit is its delta branches leaving at `wo`:
    /// their weights summed into a mirror and a refraction, with the diffuse `color` where the
    /// surface is `seen` (black from a one-sided material's back) and the index `eta`.
    fn delta_parts(&self, wo: Vec3, seen: bool, color: Rgb, eta: f32) -> ClassicParts {
        let (mut mirror, mut transmit) = (0.0, 0.0);
        for branch in self.delta_branches(wo, BsdfContext::IMPORTANCE).iter() {
            let w = luminance(branch.weight).clamp(0.0, 1.0);
            if branch.lobe.contains(Lobes::TRANSMISSION) {
                transmit += w;
            } else {
                mirror += w;
            }
        }
        ClassicParts {
            color: if seen { color } else { Rgb::ZERO },
            mirror,
            transmit,
            eta,
        }
    }

    /// The material as the classic model sees it at one hit, where the light arrives at
    /// `cos_i = |cos θ|` from the front (`front = true`: the side the outward normal points to)
    /// or the back: itself when it is classic, else its diffuse albedo as colour and its delta
    /// lobes' weights as reflectivity and transparency (Fresnel-weighted for a dielectric), the
    /// glossy lobes taken at their smooth limit, with no ambient or Phong terms. Lets the seed's
    /// photon pass and Whitted shading run over any scene.
    pub fn as_classic(&self, cos_i: f32, front: bool) -> std::borrow::Cow<'_, ClassicMaterial> {
        if let Material::Classic(m) = self {
            return std::borrow::Cow::Borrowed(m);
        }
        let parts = self.classic_parts(cos_i, front);
        let mirror = parts.mirror.clamp(0.0, 1.0);
        let transmit = parts.transmit.clamp(0.0, 1.0 - mirror);
        std::borrow::Cow::Owned(ClassicMaterial {
            dispersion: None,
            color: parts.color,
            ambient: 0.0,
            diffuse: 1.0,
            specular: 0.0,
            specular_exponent: 1.0,
            reflectivity: mirror,
            transparency: transmit,
            refractive_index: parts.eta.max(1.0),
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
            Material::RoughDielectric(d) => d.absorption,
            Material::Blend(b) => b.first.absorption().max(b.second.absorption()),
            Material::Mask(m) => m.material.absorption(),
            Material::NormalMap(m) => m.material.absorption(),
            Material::BumpMap(m) => m.material.absorption(),
            _ => Rgb::ZERO,
        }
    }
}

impl Bsdf for Material {
    #[inline]
    fn lobes(&self) -> Lobes {
        Material::lobes(self)
    }

    #[inline]
    fn two_sided(&self) -> bool {
        Material::two_sided(self)
    }

    #[inline]
    fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        Material::eval(self, wo, wi, ctx)
    }

    #[inline]
    fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        Material::pdf(self, wo, wi, ctx)
    }

    #[inline]
    fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        Material::sample(self, wo, u, ctx)
    }

    #[inline]
    fn delta_branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches {
        Material::delta_branches(self, wo, ctx)
    }
}

impl TwoSided {
    /// Mitsuba's `twosided` from its description and the one (both sides) or two (front,
    /// back) materials nested in it ([`TwoSided::sides_from_properties`]). Read from Mitsuba,
    /// one diffuse or conductor material on both sides is that material flagged two-sided, as
    /// the Mitsuba reader has always made it.
    pub fn material_from_properties(
        p: &Properties,
        nested: Vec<Nested<Material>>,
    ) -> Read<Material> {
        Ok(match (Self::sides_from_properties(p, nested)?, p.format) {
            ((front, Some(back)), _) => Material::TwoSided(Box::new(TwoSided { front, back })),
            ((Material::Diffuse(d), None), Format::Mitsuba) => Material::Diffuse(Diffuse {
                two_sided: true,
                ..d
            }),
            ((Material::Conductor(c), None), Format::Mitsuba) => Material::Conductor(Conductor {
                two_sided: true,
                ..c
            }),
            ((other, None), _) => Material::TwoSided(Box::new(TwoSided::both(other))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass() -> Material {
        Material::Dielectric(Dielectric::clear(1.5))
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
        let d = Material::Diffuse(Diffuse::new(Rgb::splat(0.5)));
        assert_eq!(d.as_classic(1.0, false).color, Rgb::ZERO);
        assert_eq!(d.as_classic(1.0, true).color, Rgb::splat(0.5));
        // In the local frame the back is z < 0: nothing reflects there.
        let below = Vec3::new(0.0, 0.6, -0.8);
        assert_eq!(d.eval(below, Vec3::Z, BsdfContext::RADIANCE), Rgb::ZERO);
        assert!(
            d.sample(
                below,
                Uniforms {
                    lobe: 0.5,
                    dir: (0.5, 0.5)
                },
                BsdfContext::RADIANCE
            )
            .is_none()
        );
        let two = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5).into(),
            two_sided: true,
        });
        assert!(two.two_sided());
        assert_eq!(two.as_classic(1.0, false).color, Rgb::splat(0.5));
    }

    #[test]
    fn photons_are_stored_on_surfaces_with_a_density_only() {
        assert!(!glass().stores_photons());
        assert!(!Material::Conductor(Conductor::mirror(Rgb::ONE)).stores_photons());
        assert!(Material::Diffuse(Diffuse::new(Rgb::splat(0.5))).stores_photons());
        let transparent = Material::Classic(ClassicMaterial {
            dispersion: None,
            transparency: 0.7,
            reflectivity: 0.2,
            ..ClassicMaterial::default()
        });
        assert!(!transparent.stores_photons());
        assert!(transparent.is_specular());
    }
}
