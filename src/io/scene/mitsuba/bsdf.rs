//! `<bsdf>`: Mitsuba's materials as caustic's (every BSDF of [`crate::material`] under its
//! Mitsuba name and parameters), and the named indices of refraction.

use super::document::MAX_NESTING;
use super::xml::{El, Loc, Nested, Props, Read, Val, quoted};
use super::{Reader, check, plugin_type};
use crate::bsdf::microfacet::Roughness;
use crate::bsdf::principled::eta_from_specular;
use crate::color::Rgb;
use crate::io::scene::suggest::did_you_mean;
use crate::material::{
    Blend, BumpMap, Conductor, Dielectric, Diffuse, Mask, Material, Microfacet, MicrofacetKind,
    NormalMap, PerturbOptions, Plastic, Principled, PrincipledParts, PrincipledThin,
    RoughConductor, RoughDielectric, RoughPlastic, ThinDielectric, ThinParts, ThinSamplingRates,
    TwoSided,
};
use crate::spectrum::{NamedConductor, SpectrumUse};
use crate::texture::{Channels, ColorValue, ScalarValue, Texture, Textured};

/// Mitsuba's named indices of refraction (`include/mitsuba/render/ior.h`), matched without
/// regard to case.
pub const NAMED_IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// An index of refraction: a `<float>`, or a `<string>` naming one of Mitsuba's materials.
fn ior(props: &Props, name: &'static str, default: &str) -> Read<f32> {
    let Some(p) = props.value(name) else {
        return Ok(NAMED_IORS.iter().find(|(n, _)| *n == default).unwrap().1);
    };
    match &p.val {
        Val::Float(v) => check(*v, &p.loc(), |v| v > 0.0, "greater than 0"),
        Val::Str(value) => {
            let lower = value.to_ascii_lowercase();
            NAMED_IORS
                .iter()
                .find(|(n, _)| *n == lower)
                .map(|&(_, v)| v)
                .ok_or_else(|| {
                    let names = NAMED_IORS.iter().map(|(n, _)| *n);
                    p.loc().problem(format!(
                        "unknown material {value:?} for `{name}`{}; Mitsuba names {}, or give a <float>",
                        did_you_mean(&lower, names.clone(), "`"),
                        quoted(names)
                    ))
                })
        }
        _ => Err(p.el.problem(format!(
            "`{name}` must be a <float> or a <string> naming a material, found {}",
            p.val.kind()
        ))),
    }
}

/// An index of refraction that may be left out (`None`).
fn ior_given(props: &Props, name: &'static str, default: &str) -> Read<(f32, bool)> {
    let given = props.value(name).is_some();
    Ok((ior(props, name, default)?, given))
}

/// A roughness: a number of at least 0 (Mitsuba clamps it to 10⁻⁴, with a warning at 0).
fn roughness(props: &Props, name: &'static str, default: f32) -> Read<(f32, Option<Loc>)> {
    match props.float(name)? {
        None => Ok((default, None)),
        Some((v, loc)) => Ok((check(v, &loc, |v| v >= 0.0, "at least 0")?, Some(loc))),
    }
}

/// The BSDF plugins of Mitsuba that caustic reads, in the order its messages list them.
const BSDF_TYPES: &[&str] = &[
    "diffuse",
    "dielectric",
    "thindielectric",
    "roughdielectric",
    "conductor",
    "roughconductor",
    "plastic",
    "roughplastic",
    "principled",
    "principledthin",
    "blendbsdf",
    "mask",
    "twosided",
    "normalmap",
    "bumpmap",
];

/// The BSDF plugins of Mitsuba that caustic does not read, each with the reason its message
/// gives (rather than a mere "unknown type").
const UNSUPPORTED_BSDFS: &[(&str, &str)] = &[
    ("null", "caustic has no invisible surfaces"),
    ("measured", "caustic has no measured materials"),
    ("hair", "caustic has no hair"),
    ("polarizer", "caustic does not trace polarisation"),
    ("retarder", "caustic does not trace polarisation"),
    ("pplastic", "caustic does not trace polarisation"),
    ("circular", "caustic does not trace polarisation"),
];

/// Mitsuba refuses a rough dielectric or rough plastic whose interior and exterior indices of
/// refraction are equal; the error points at the first of the parameters `at` that is given
/// (or where `int_ior` is missing).
fn check_iors_differ(props: &Props, int_ior: f32, ext_ior: f32, at: &[&'static str]) -> Read<()> {
    if int_ior != ext_ior {
        return Ok(());
    }
    let loc = at
        .iter()
        .find_map(|name| props.value(name))
        .map_or_else(|| props.missing("float", "int_ior"), |p| p.loc());
    Err(loc.problem(format!(
        "the interior and exterior indices of refraction must differ (both {int_ior}), as \
         Mitsuba requires"
    )))
}

impl Reader {
    /// A reflectance-like colour parameter (a constant in [0, 1] or a texture).
    fn reflectance(&mut self, props: &Props, name: &'static str, default: f32) -> Read<ColorValue> {
        self.color_value(props, name, default, SpectrumUse::Reflectance)
    }

    /// A conductor's complex index of refraction: Mitsuba's `material` (a named conductor, or
    /// `"none"`, the default, a perfect mirror: `None`) or its `eta` and `k` (each a constant or
    /// a texture), never both.
    fn complex_ior(&mut self, props: &Props) -> Read<Option<(ColorValue, ColorValue)>> {
        let material = props.string("material")?;
        let given =
            |name: &'static str| props.texture(name).is_some() || props.value(name).is_some();
        let (eta_given, k_given) = (given("eta"), given("k"));
        match material {
            Some((name, loc)) if name != "none" => {
                if eta_given || k_given {
                    let p = props
                        .value(if eta_given { "eta" } else { "k" })
                        .expect("given");
                    return Err(p.loc().problem(format!(
                        "give either `material` (here {name:?}, at {}) or `eta` and `k`, not \
                         both (as Mitsuba requires)",
                        loc.field
                    )));
                }
                let named = NamedConductor::find(name).ok_or_else(|| {
                    loc.problem(format!(
                        "unknown conductor {name:?}{}; Mitsuba names {}, or \"none\" (a \
                         perfect mirror)",
                        did_you_mean(name, NamedConductor::names(), "`"),
                        quoted(NamedConductor::names())
                    ))
                })?;
                let (eta, k) = named.rgb();
                Ok(Some((eta.into(), k.into())))
            }
            // Mitsuba's defaults η = 0, k = 1: reflectance 1 at every angle.
            _ if !eta_given && !k_given => Ok(None),
            _ => Ok(Some((
                self.color_value(props, "eta", 0.0, SpectrumUse::Unbounded)?,
                self.color_value(props, "k", 1.0, SpectrumUse::Unbounded)?,
            ))),
        }
    }

    /// A textured roughness: a `<float>` of at least 0 or a `<texture>`.
    fn roughness_value(
        &mut self,
        props: &Props,
        name: &'static str,
    ) -> Read<(ScalarValue, Option<Loc>)> {
        let (v, loc) = self.scalar_value(props, name, 0.1)?;
        if let (Textured::Constant(a), Some(loc)) = (&v, &loc) {
            check(*a, loc, |a| a >= 0.0, "at least 0")?;
        }
        Ok((v, loc))
    }

    /// The microfacet distribution of a rough BSDF: `distribution` (default `beckmann`),
    /// `alpha` or both `alpha_u` and `alpha_v` (default 0.1), `sample_visible`.
    fn distribution(&mut self, props: &Props, isotropic_only: bool) -> Read<Roughness> {
        let kind = match props.string("distribution")? {
            None => MicrofacetKind::Beckmann,
            Some((name, loc)) => MicrofacetKind::from_name(name).ok_or_else(|| {
                loc.problem(format!(
                    "unknown distribution {name:?}{}; Mitsuba has \"beckmann\" and \"ggx\"",
                    did_you_mean(&name.to_ascii_lowercase(), ["beckmann", "ggx"], "`")
                ))
            })?,
        };
        let given =
            |name: &'static str| props.texture(name).is_some() || props.value(name).is_some();
        let (given_u, given_v) = (given("alpha_u"), given("alpha_v"));
        let (alpha_u, alpha_v, at) = if given_u || given_v {
            if let Some(p) = props.value("alpha") {
                return Err(p.el.problem(
                    "give either `alpha` or `alpha_u` and `alpha_v`, not both (as Mitsuba requires)",
                ));
            }
            if !(given_u && given_v) {
                let (missing, given) = if given_u {
                    ("alpha_v", "alpha_u")
                } else {
                    ("alpha_u", "alpha_v")
                };
                let p = props.value(given).expect("one of the two is given");
                return Err(p.el.problem(format!(
                    "`{given}` needs `{missing}` too (Mitsuba requires both for an anisotropic \
                     distribution)"
                )));
            }
            if isotropic_only {
                let (u, _) = roughness(props, "alpha_u", 0.1)?;
                let (v, _) = roughness(props, "alpha_v", 0.1)?;
                if u != v {
                    let p = props.value("alpha_u").expect("anisotropy needs alpha_u");
                    return Err(p.el.problem(format!(
                        "{} does not support an anisotropic distribution (alpha_u {u} ≠ alpha_v \
                         {v}), as in Mitsuba: give one `alpha`",
                        props.owner.describe()
                    )));
                }
                (u.into(), v.into(), None)
            } else {
                let (u, at_u) = self.roughness_value(props, "alpha_u")?;
                let (v, _) = self.roughness_value(props, "alpha_v")?;
                (u, v, at_u)
            }
        } else if isotropic_only {
            // Mitsuba's rough plastic takes a number, not a texture, for its roughness.
            let (a, at) = roughness(props, "alpha", 0.1)?;
            (a.into(), a.into(), at)
        } else {
            let (a, at) = self.roughness_value(props, "alpha")?;
            (a.clone(), a, at)
        };
        let zero = |a: &ScalarValue| matches!(a, Textured::Constant(v) if *v == 0.0);
        if (zero(&alpha_u) || zero(&alpha_v))
            && let Some(loc) = &at
        {
            self.warn(
                loc,
                "a microfacet roughness of 0 is taken as 10⁻⁴, as Mitsuba does; the smooth \
                 BSDF (\"conductor\", \"dielectric\", \"plastic\") is the same and faster",
            );
        }
        let sample_visible = props.boolean("sample_visible")?.is_none_or(|(b, _)| b);
        Ok(Roughness {
            kind,
            alpha_u,
            alpha_v,
            sample_visible,
        })
    }

    /// A nested `<bsdf>` (or a `<ref>` to one) as a material of its own.
    fn nested_material(&mut self, inner: Nested) -> Read<Material> {
        if inner.site.tag() == "ref" {
            let index = self.bsdf(inner.obj)?;
            Ok(self.materials[index].clone())
        } else {
            self.bsdf_material(inner.obj)
        }
    }

    /// The material index of a `<bsdf>` element, read once however often it is referenced.
    pub(super) fn bsdf(&mut self, el: El) -> Read<usize> {
        if let Some(&index) = self.material_of.get(&el.id()) {
            // A material nested by reference brings its mesh attributes to its parent.
            if let Some(uses) = self.material_attributes.get(&index) {
                self.attribute_uses.extend(uses.iter().cloned());
            }
            return Ok(index);
        }
        let start = self.attribute_uses.len();
        let material = self.bsdf_material(el)?;
        let index = self.materials.len();
        self.materials.push(material);
        self.material_of.insert(el.id(), index);
        if self.attribute_uses.len() > start {
            let uses = self.attribute_uses[start..].to_vec();
            self.material_attributes.insert(index, uses);
        }
        Ok(index)
    }

    /// The material a `<bsdf>` element describes.
    fn bsdf_material(&mut self, el: El) -> Read<Material> {
        if !self.reading.insert(el.id()) {
            return Err(el.problem("this <bsdf> refers to itself through <ref>s"));
        }
        if self.reading.len() > MAX_NESTING {
            self.reading.remove(&el.id());
            return Err(el.problem(format!(
                "<bsdf>s nest more than {MAX_NESTING} deep through <ref>s, the limit for a scene"
            )));
        }
        let result = self.bsdf_material_inner(el);
        self.reading.remove(&el.id());
        result
    }

    /// The material a `<bsdf>` element describes, once [`Self::bsdf_material`] has guarded
    /// against `<ref>` cycles: its plugin type picks the reader of its parameters, and every
    /// parameter left unread is an error.
    fn bsdf_material_inner(&mut self, el: El) -> Read<Material> {
        let kind = plugin_type(&el, "bsdf", BSDF_TYPES, UNSUPPORTED_BSDFS)?;
        let nested: &[&str] = match kind {
            "twosided" | "blendbsdf" | "mask" | "normalmap" => &["bsdf"],
            // Mitsuba's bump map takes its height field as a nested texture of any name.
            "bumpmap" => &["bsdf", "texture"],
            _ => &[],
        };
        let props = Props::read(el, nested)?;
        let material = match kind {
            "diffuse" => Material::Diffuse(Diffuse {
                reflectance: self.reflectance(&props, "reflectance", 0.5)?,
                two_sided: false,
            }),
            "dielectric" => self.dielectric(&props)?,
            "thindielectric" => Material::ThinDielectric(ThinDielectric {
                eta: ior(&props, "int_ior", "bk7")? / ior(&props, "ext_ior", "air")?,
                specular_reflectance: self.reflectance(&props, "specular_reflectance", 1.0)?,
                specular_transmittance: self.reflectance(&props, "specular_transmittance", 1.0)?,
            }),
            "roughdielectric" => self.rough_dielectric(&props)?,
            "conductor" => Material::Conductor(Conductor {
                complex_ior: self.complex_ior(&props)?,
                reflectance: self.reflectance(&props, "specular_reflectance", 1.0)?,
                two_sided: false,
            }),
            "roughconductor" => self.rough_conductor(&props)?,
            "plastic" | "roughplastic" => self.plastic(kind == "roughplastic", &props)?,
            "principled" => Material::Principled(Box::new(self.principled(&props)?)),
            "principledthin" => Material::PrincipledThin(Box::new(self.principled_thin(&props)?)),
            "blendbsdf" => self.blend(&el, &props)?,
            "mask" => self.mask(&el, &props)?,
            "normalmap" | "bumpmap" => self.perturbed(kind, &el, &props)?,
            _ => self.two_sided(&el, &props)?,
        };
        props.finish()?;
        Ok(material)
    }

    /// Mitsuba's smooth `dielectric`; caustic's absorption inside it is Mitsuba's none.
    fn dielectric(&mut self, props: &Props) -> Read<Material> {
        let int_ior = ior(props, "int_ior", "bk7")?;
        let ext_ior = ior(props, "ext_ior", "air")?;
        Ok(Material::Dielectric(Dielectric {
            int_ior,
            ext_ior,
            absorption: Rgb::ZERO,
            specular_reflectance: self.reflectance(props, "specular_reflectance", 1.0)?,
            specular_transmittance: self.reflectance(props, "specular_transmittance", 1.0)?,
        }))
    }

    /// Mitsuba's `roughdielectric`, whose two indices of refraction must differ.
    fn rough_dielectric(&mut self, props: &Props) -> Read<Material> {
        let (int_ior, _) = ior_given(props, "int_ior", "bk7")?;
        let (ext_ior, _) = ior_given(props, "ext_ior", "air")?;
        check_iors_differ(props, int_ior, ext_ior, &["int_ior", "ext_ior"])?;
        Ok(Material::RoughDielectric(RoughDielectric {
            distribution: self.distribution(props, false)?,
            eta: int_ior / ext_ior,
            specular_reflectance: self.reflectance(props, "specular_reflectance", 1.0)?,
            specular_transmittance: self.reflectance(props, "specular_transmittance", 1.0)?,
            absorption: Rgb::ZERO,
        }))
    }

    /// Mitsuba's `roughconductor`; with no `material`, `eta` or `k` it takes Mitsuba's
    /// defaults η = 0, k = 1 (reflectance 1 at every angle), as the smooth one does.
    fn rough_conductor(&mut self, props: &Props) -> Read<Material> {
        let (eta, k) = self
            .complex_ior(props)?
            .unwrap_or((Rgb::ZERO.into(), Rgb::ONE.into()));
        Ok(Material::RoughConductor(RoughConductor {
            distribution: self.distribution(props, false)?,
            eta,
            k,
            specular_reflectance: self.reflectance(props, "specular_reflectance", 1.0)?,
        }))
    }

    /// Mitsuba's `plastic` and (`rough`) `roughplastic`, which share their parameters; the
    /// rough one adds an isotropic distribution whose roughness is a number, not a texture,
    /// and needs two different indices of refraction.
    fn plastic(&mut self, rough: bool, props: &Props) -> Read<Material> {
        let int_ior = ior(props, "int_ior", "polypropylene")?;
        let ext_ior = ior(props, "ext_ior", "air")?;
        let diffuse = self.reflectance(props, "diffuse_reflectance", 0.5)?;
        let specular = self.reflectance(props, "specular_reflectance", 1.0)?;
        let nonlinear = props.boolean("nonlinear")?.is_some_and(|(b, _)| b);
        if !rough {
            return Ok(Material::Plastic(Plastic::new(
                diffuse,
                specular,
                int_ior / ext_ior,
                nonlinear,
            )));
        }
        check_iors_differ(props, int_ior, ext_ior, &["int_ior"])?;
        let d = self.distribution(props, true)?;
        let constant = |a: &ScalarValue| match a {
            Textured::Constant(v) => *v,
            Textured::Texture(_) => unreachable!("rough plastic roughness is a number"),
        };
        let distribution = Microfacet {
            sample_visible: d.sample_visible,
            ..Microfacet::new(d.kind, constant(&d.alpha_u), constant(&d.alpha_v))
        };
        Ok(Material::RoughPlastic(Box::new(RoughPlastic::new(
            distribution,
            diffuse,
            specular,
            int_ior / ext_ior,
            nonlinear,
        ))))
    }

    /// Mitsuba's `blendbsdf`: exactly two nested `<bsdf>`s and the `weight` of the second,
    /// which (unlike Mitsuba's other parameters) has no default.
    fn blend(&mut self, el: &El, props: &Props) -> Read<Material> {
        let weight = match self.scalar_value(props, "weight", 0.5)? {
            (Textured::Constant(w), Some(loc)) => {
                check(w, &loc, |w| (0.0..=1.0).contains(&w), "in [0, 1]")?.into()
            }
            (w @ Textured::Texture(_), _) => w,
            (_, None) => {
                return Err(props.missing("float", "weight").problem(
                    "a \"blendbsdf\" needs its `weight` (the share of the second \
                     <bsdf>, in [0, 1]), as in Mitsuba",
                ));
            }
        };
        let [first, second] = match props.nested.as_slice() {
            [a, b] => [*a, *b],
            [_, _, third, ..] => {
                return Err(third
                    .site
                    .problem("a \"blendbsdf\" blends two <bsdf>s; this is a third"));
            }
            _ => {
                return Err(el.problem("a \"blendbsdf\" needs the two <bsdf>s it blends"));
            }
        };
        Ok(Material::Blend(Box::new(Blend {
            weight,
            first: self.nested_material(first)?,
            second: self.nested_material(second)?,
        })))
    }

    /// Mitsuba's `mask`: one nested `<bsdf>` and its `opacity` (default 0.5).
    fn mask(&mut self, el: &El, props: &Props) -> Read<Material> {
        let opacity = match self.scalar_value(props, "opacity", 0.5)? {
            (Textured::Constant(o), Some(loc)) => {
                check(o, &loc, |o| (0.0..=1.0).contains(&o), "in [0, 1]")?.into()
            }
            (o, _) => o,
        };
        let inner = match props.nested.as_slice() {
            [one] => *one,
            [_, second, ..] => {
                return Err(second
                    .site
                    .problem("a \"mask\" holds one <bsdf>; this is a second"));
            }
            [] => return Err(el.problem("a \"mask\" needs the <bsdf> it masks")),
        };
        Ok(Material::Mask(Box::new(Mask {
            opacity,
            material: self.nested_material(inner)?,
        })))
    }

    /// Mitsuba's `normalmap` (an RGB texture named `normalmap`) and `bumpmap` (one nested
    /// texture of any name, a bitmap, and its `scale`), each over one nested BSDF, with the
    /// switches they share.
    fn perturbed(&mut self, kind: &str, el: &El, props: &Props) -> Read<Material> {
        let (bsdfs, textures): (Vec<Nested>, Vec<Nested>) =
            props.nested.iter().partition(|n| n.obj.tag() == "bsdf");
        let inner = match bsdfs.as_slice() {
            [one] => *one,
            [_, second, ..] => {
                return Err(second
                    .site
                    .problem(format!("a {kind:?} holds one <bsdf>; this is a second")));
            }
            [] => {
                return Err(el.problem(format!(
                    "a {kind:?} needs the <bsdf> whose shading normal it bends"
                )));
            }
        };
        let options = PerturbOptions {
            flip_invalid_normals: props
                .boolean("flip_invalid_normals")?
                .is_none_or(|(b, _)| b),
            shadowing: props
                .boolean("use_shadowing_function")?
                .is_none_or(|(b, _)| b),
        };
        if kind == "normalmap" {
            let Some((texture_el, loc)) = props.texture("normalmap") else {
                if let Some(p) = props.value("normalmap") {
                    return Err(p.el.problem(format!(
                        "`normalmap` must be a <texture> (an RGB \"bitmap\" of normals), found {}",
                        p.val.kind()
                    )));
                }
                return Err(props.missing("texture", "normalmap").problem(
                    "a \"normalmap\" needs its `normalmap` <texture> (an RGB \"bitmap\" whose \
                     colours encode the normals)",
                ));
            };
            let normals = self.texture(texture_el)?;
            let rgb = match &*normals {
                Texture::Bitmap(b) => b.channels() == Channels::Rgb,
                Texture::RawConstant(r) => r.channels == 3,
                _ => false,
            };
            if !rgb {
                return Err(loc.problem(
                    "the `normalmap` texture must be an RGB \"bitmap\" or a three-channel \
                     \"rawconstant\" (Mitsuba reads the normal from three channels; a \
                     one-channel one, a \"checkerboard\" or a mesh attribute has none here)",
                ));
            }
            return Ok(Material::NormalMap(Box::new(NormalMap {
                normals,
                material: self.nested_material(inner)?,
                options,
            })));
        }
        let mut given: Vec<(El, Loc)> = props.textures_of_any_name();
        given.extend(textures.iter().map(|n| (n.obj, n.site.loc())));
        let (texture_el, loc) = match given.as_slice() {
            [one] => one.clone(),
            [_, (_, second), ..] => {
                return Err(second.problem(
                    "a \"bumpmap\" takes one <texture> (its height field); this is a second",
                ));
            }
            [] => {
                return Err(
                    el.problem("a \"bumpmap\" needs a nested <texture> (a \"bitmap\" of heights)")
                );
            }
        };
        let heights = self.texture(texture_el)?;
        if !matches!(&*heights, Texture::Bitmap(_)) {
            return Err(loc.problem(
                "a \"bumpmap\" needs the slopes of its height field, which only a \"bitmap\" \
                 has (Mitsuba gives no gradient for a \"checkerboard\")",
            ));
        }
        let scale = match props.float("scale")? {
            None => 1.0,
            Some((v, loc)) => check(v, &loc, f32::is_finite, "a finite number")?,
        };
        Ok(Material::BumpMap(Box::new(BumpMap {
            heights,
            scale,
            material: self.nested_material(inner)?,
            options,
        })))
    }

    /// Mitsuba's `twosided`: one nested BSDF for both sides, or a front and a back one; none
    /// may transmit.
    fn two_sided(&mut self, el: &El, props: &Props) -> Read<Material> {
        let (front, back) = match props.nested.as_slice() {
            [] => {
                return Err(el.problem("a \"twosided\" <bsdf> needs the <bsdf> it makes two-sided"));
            }
            [one] => (*one, None),
            [a, b] => (*a, Some(*b)),
            [_, _, third, ..] => {
                return Err(third.site.problem(
                    "a \"twosided\" <bsdf> takes at most two <bsdf>s (front and back); this is \
                     a third",
                ));
            }
        };
        let mut sides = Vec::new();
        for inner in std::iter::once(front).chain(back) {
            let material = self.nested_material(inner)?;
            if material.is_transmissive() {
                return Err(inner.site.problem(
                    "a \"twosided\" <bsdf> cannot hold a material that transmits light (a \
                     dielectric, a mask...), which already has two sides, as in Mitsuba",
                ));
            }
            sides.push(material);
        }
        let back = (sides.len() == 2).then(|| sides.pop()).flatten();
        let front = sides.pop().expect("the front was read");
        Ok(match (front, back) {
            (front, Some(back)) => Material::TwoSided(Box::new(TwoSided { front, back })),
            // One material on both sides: the two that are two-sided by a flag stay so.
            (Material::Diffuse(d), None) => Material::Diffuse(Diffuse {
                two_sided: true,
                ..d
            }),
            (Material::Conductor(c), None) => Material::Conductor(Conductor {
                two_sided: true,
                ..c
            }),
            (other, None) => Material::TwoSided(Box::new(TwoSided::both(other))),
        })
    }

    /// Mitsuba's default material, diffuse with reflectance 0.5, shared by every shape that
    /// names none.
    pub(super) fn default_material(&mut self) -> usize {
        *self.default_material.get_or_insert_with(|| {
            self.materials.push(Material::Diffuse(Diffuse {
                reflectance: Rgb::splat(0.5).into(),
                two_sided: false,
            }));
            self.materials.len() - 1
        })
    }
}

impl Reader {
    /// Mitsuba's `principled`: every parameter a number in [0, 1] or a texture but `eta` (or
    /// `specular`, never both) and the sampling rates; a part is switched on when its parameter
    /// is given and not the number 0 (a texture always switches it on).
    fn principled(&mut self, props: &Props) -> Read<Principled> {
        let mut fraction = |name: &'static str, default: f32| -> Read<(ScalarValue, bool)> {
            match self.scalar_value(props, name, default)? {
                (Textured::Constant(v), Some(loc)) => Ok((
                    check(v, &loc, |v| (0.0..=1.0).contains(&v), "in [0, 1]")?.into(),
                    v != 0.0,
                )),
                (v @ Textured::Texture(_), _) => Ok((v, true)),
                (v, None) => Ok((v, false)),
            }
        };
        let (roughness, _) = fraction("roughness", 0.5)?;
        let (anisotropic, has_anisotropic) = fraction("anisotropic", 0.0)?;
        let (metallic, has_metallic) = fraction("metallic", 0.0)?;
        let (spec_trans, has_spec_trans) = fraction("spec_trans", 0.0)?;
        let (spec_tint, has_spec_tint) = fraction("spec_tint", 0.0)?;
        let (sheen, has_sheen) = fraction("sheen", 0.0)?;
        let (sheen_tint, has_sheen_tint) = fraction("sheen_tint", 0.0)?;
        let (flatness, has_flatness) = fraction("flatness", 0.0)?;
        let (clearcoat, has_clearcoat) = fraction("clearcoat", 0.0)?;
        let (clearcoat_gloss, _) = fraction("clearcoat_gloss", 0.0)?;
        let rate = |name: &'static str| -> Read<f32> {
            match props.float(name)? {
                None => Ok(1.0),
                Some((v, loc)) => check(v, &loc, |v| v >= 0.0, "at least 0"),
            }
        };
        let eta = match (props.float("eta")?, props.float("specular")?) {
            (Some(_), Some((_, loc))) => {
                return Err(loc.problem(
                    "give either `eta` or `specular` (which Mitsuba turns into eta), not both",
                ));
            }
            (Some((eta, loc)), None) => {
                let eta = check(eta, &loc, |e| e > 0.0, "greater than 0")?;
                // Mitsuba: η = 1 is implausible for transmission.
                if has_spec_trans && eta == 1.0 {
                    1.001
                } else {
                    eta
                }
            }
            (None, specular) => {
                let specular = match specular {
                    None => 0.5,
                    Some((s, loc)) => check(s, &loc, |s| (0.0..=1.0).contains(&s), "in [0, 1]")?,
                };
                let specular = if has_spec_trans && specular == 0.0 {
                    1e-3
                } else {
                    specular
                };
                eta_from_specular(specular)
            }
        };
        Ok(Principled {
            base_color: self.reflectance(props, "base_color", 0.5)?,
            roughness,
            anisotropic,
            metallic,
            spec_trans,
            eta,
            spec_tint,
            sheen,
            sheen_tint,
            flatness,
            clearcoat,
            clearcoat_gloss,
            diffuse_sampling_rate: rate("diffuse_reflectance_sampling_rate")?,
            specular_sampling_rate: rate("main_specular_sampling_rate")?,
            clearcoat_sampling_rate: rate("clearcoat_sampling_rate")?,
            has: PrincipledParts {
                anisotropic: has_anisotropic,
                spec_trans: has_spec_trans,
                sheen: has_sheen,
                sheen_tint: has_sheen_tint,
                flatness: has_flatness,
                spec_tint: has_spec_tint,
                metallic: has_metallic,
                clearcoat: has_clearcoat,
            },
        })
    }

    /// Mitsuba's `principledthin`: every parameter a number or a texture, in [0, 1] but
    /// `diff_trans` (in [0, 2]), `eta` (greater than 0) and the four sampling rates (at least 0,
    /// not all 0); a part is switched on when its parameter is given and not the number 0 (a
    /// texture always switches it on).
    fn principled_thin(&mut self, props: &Props) -> Read<PrincipledThin> {
        let mut ranged = |name: &'static str,
                          default: f32,
                          ok: fn(f32) -> bool,
                          rule: &'static str|
         -> Read<(ScalarValue, bool)> {
            match self.scalar_value(props, name, default)? {
                (Textured::Constant(v), Some(loc)) => {
                    Ok((check(v, &loc, ok, rule)?.into(), v != 0.0))
                }
                (v @ Textured::Texture(_), _) => Ok((v, true)),
                (v, None) => Ok((v, false)),
            }
        };
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let (roughness, _) = ranged("roughness", 0.5, unit, "in [0, 1]")?;
        let (anisotropic, has_anisotropic) = ranged("anisotropic", 0.0, unit, "in [0, 1]")?;
        let (spec_trans, has_spec_trans) = ranged("spec_trans", 0.0, unit, "in [0, 1]")?;
        let (spec_tint, has_spec_tint) = ranged("spec_tint", 0.0, unit, "in [0, 1]")?;
        let (sheen, has_sheen) = ranged("sheen", 0.0, unit, "in [0, 1]")?;
        let (sheen_tint, has_sheen_tint) = ranged("sheen_tint", 0.0, unit, "in [0, 1]")?;
        let (flatness, has_flatness) = ranged("flatness", 0.0, unit, "in [0, 1]")?;
        let (diff_trans, has_diff_trans) =
            ranged("diff_trans", 0.0, |v| (0.0..=2.0).contains(&v), "in [0, 2]")?;
        let (eta, _) = ranged("eta", 1.5, |e| e > 0.0, "greater than 0")?;
        let rate = |name: &'static str| -> Read<f32> {
            match props.float(name)? {
                None => Ok(1.0),
                Some((v, loc)) => check(v, &loc, |v| v >= 0.0, "at least 0"),
            }
        };
        let rates = ThinSamplingRates {
            spec_reflect: rate("specular_reflectance_sampling_rate")?,
            spec_trans: rate("specular_transmittance_sampling_rate")?,
            diff_reflect: rate("diffuse_reflectance_sampling_rate")?,
            diff_trans: rate("diffuse_transmittance_sampling_rate")?,
        };
        if !rates.samples_a_lobe() {
            let loc = props
                .float("diffuse_reflectance_sampling_rate")?
                .map(|(_, loc)| loc)
                .expect("a rate of 0 was given");
            return Err(loc.problem(
                "the four sampling rates of a \"principledthin\" are all 0: no lobe could \
                 be sampled",
            ));
        }
        Ok(PrincipledThin {
            base_color: self.reflectance(props, "base_color", 0.5)?,
            roughness,
            anisotropic,
            spec_trans,
            eta,
            spec_tint,
            sheen,
            sheen_tint,
            flatness,
            diff_trans,
            rates,
            has: ThinParts {
                anisotropic: has_anisotropic,
                spec_trans: has_spec_trans,
                sheen: has_sheen,
                sheen_tint: has_sheen_tint,
                flatness: has_flatness,
                spec_tint: has_spec_tint,
                diff_trans: has_diff_trans,
            },
        })
    }
}
