//! `<bsdf>`: Mitsuba's materials as caustic's (every BSDF of [`crate::material`] under its
//! Mitsuba name and parameters), and the named indices of refraction.

use super::document::MAX_NESTING;
use super::xml::{El, Loc, Nested, Props, Read, Val, did_you_mean, quoted};
use super::{Reader, check, plugin_type};
use crate::bsdf::principled::eta_from_specular;
use crate::color::Rgb;
use crate::material::{
    Blend, Conductor, Dielectric, Diffuse, Mask, Material, Microfacet, MicrofacetKind, Plastic,
    Principled, PrincipledParts, RoughConductor, RoughDielectric, RoughPlastic, ThinDielectric,
    TwoSided,
};
use crate::spectrum::{NamedConductor, SpectrumUse};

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

/// A colour whose channels must lie in [0, 1] (a reflectance), as Mitsuba requires of
/// non-emitter RGB values.
fn reflectance(props: &Props, name: &'static str, default: f32) -> Read<Rgb> {
    match props.color(name)? {
        None => Ok(Rgb::splat(default)),
        Some((c, loc)) => {
            if c.min_element() < 0.0 || c.max_element() > 1.0 {
                return Err(loc.problem(format!(
                    "`{name}` must lie in [0, 1] in every channel, found ({}, {}, {})",
                    c.x, c.y, c.z
                )));
            }
            Ok(c)
        }
    }
}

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
                        did_you_mean(&lower, names.clone()),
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

/// A conductor's complex index of refraction: Mitsuba's `material` (a named conductor, or
/// `"none"`, the default, a perfect mirror: `None`) or its `eta` and `k`, never both.
fn complex_ior(props: &Props) -> Read<Option<(Rgb, Rgb)>> {
    let material = props.string("material")?;
    let eta = props.color_as("eta", SpectrumUse::Unbounded)?;
    let k = props.color_as("k", SpectrumUse::Unbounded)?;
    for (c, name) in [(&eta, "eta"), (&k, "k")] {
        if let Some((v, loc)) = c {
            if v.min_element() < 0.0 || !v.is_finite() {
                return Err(loc.problem(format!(
                    "`{name}` must be at least 0 in every channel, found ({}, {}, {})",
                    v.x, v.y, v.z
                )));
            }
        }
    }
    match material {
        Some((name, loc)) if name != "none" => {
            if let Some((_, at)) = eta.as_ref().or(k.as_ref()) {
                return Err(at.problem(format!(
                    "give either `material` (here {name:?}, at {}) or `eta` and `k`, not both \
                     (as Mitsuba requires)",
                    loc.field
                )));
            }
            let named = NamedConductor::find(name).ok_or_else(|| {
                loc.problem(format!(
                    "unknown conductor {name:?}{}; Mitsuba names {}, or \"none\" (a perfect \
                     mirror)",
                    did_you_mean(name, NamedConductor::names()),
                    quoted(NamedConductor::names())
                ))
            })?;
            Ok(Some(named.rgb()))
        }
        // Mitsuba's defaults η = 0, k = 1: reflectance 1 at every angle.
        _ if eta.is_none() && k.is_none() => Ok(None),
        _ => Ok(Some((
            eta.map_or(Rgb::ZERO, |(v, _)| v),
            k.map_or(Rgb::ONE, |(v, _)| v),
        ))),
    }
}

/// A roughness: a number of at least 0 (Mitsuba clamps it to 10⁻⁴, with a warning at 0).
fn roughness(props: &Props, name: &'static str, default: f32) -> Read<(f32, Option<Loc>)> {
    match props.float(name)? {
        None => Ok((default, None)),
        Some((v, loc)) => Ok((check(v, &loc, |v| v >= 0.0, "at least 0")?, Some(loc))),
    }
}

impl Reader {
    /// The microfacet distribution of a rough BSDF: `distribution` (default `beckmann`),
    /// `alpha` or both `alpha_u` and `alpha_v` (default 0.1), `sample_visible`.
    fn distribution(&mut self, props: &Props, isotropic_only: bool) -> Read<Microfacet> {
        let kind = match props.string("distribution")? {
            None => MicrofacetKind::Beckmann,
            Some((name, loc)) => MicrofacetKind::from_name(name).ok_or_else(|| {
                loc.problem(format!(
                    "unknown distribution {name:?}{}; Mitsuba has \"beckmann\" and \"ggx\"",
                    did_you_mean(&name.to_ascii_lowercase(), ["beckmann", "ggx"])
                ))
            })?,
        };
        let given_u = props.value("alpha_u").is_some();
        let given_v = props.value("alpha_v").is_some();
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
            let (u, at_u) = roughness(props, "alpha_u", 0.1)?;
            let (v, _) = roughness(props, "alpha_v", 0.1)?;
            (u, v, at_u)
        } else {
            let (a, at) = roughness(props, "alpha", 0.1)?;
            (a, a, at)
        };
        if isotropic_only && alpha_u != alpha_v {
            let p = props.value("alpha_u").expect("anisotropy needs alpha_u");
            return Err(p.el.problem(format!(
                "{} does not support an anisotropic distribution (alpha_u {alpha_u} ≠ alpha_v \
                 {alpha_v}), as in Mitsuba: give one `alpha`",
                props.owner.describe()
            )));
        }
        if (alpha_u == 0.0 || alpha_v == 0.0)
            && let Some(loc) = &at
        {
            self.warn(
                loc,
                "a microfacet roughness of 0 is taken as 10⁻⁴, as Mitsuba does; the smooth \
                 BSDF (\"conductor\", \"dielectric\", \"plastic\") is the same and faster",
            );
        }
        let sample_visible = props.boolean("sample_visible")?.is_none_or(|(b, _)| b);
        Ok(Microfacet {
            sample_visible,
            ..Microfacet::new(kind, alpha_u, alpha_v)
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
            return Ok(index);
        }
        let material = self.bsdf_material(el)?;
        let index = self.materials.len();
        self.materials.push(material);
        self.material_of.insert(el.id(), index);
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

    fn bsdf_material_inner(&mut self, el: El) -> Read<Material> {
        let kind = plugin_type(
            &el,
            "bsdf",
            &[
                "diffuse",
                "dielectric",
                "thindielectric",
                "roughdielectric",
                "conductor",
                "roughconductor",
                "plastic",
                "roughplastic",
                "principled",
                "blendbsdf",
                "mask",
                "twosided",
            ],
            &[
                (
                    "principledthin",
                    "caustic has no thin principled BSDF (\"principled\" and \"thindielectric\" \
                     are supported)",
                ),
                (
                    "bumpmap",
                    "caustic has no bump maps yet (they need textures)",
                ),
                (
                    "normalmap",
                    "caustic has no normal maps yet (they need textures)",
                ),
                ("null", "caustic has no invisible surfaces"),
                ("measured", "caustic has no measured materials"),
                ("hair", "caustic has no hair"),
                ("polarizer", "caustic does not trace polarisation"),
                ("retarder", "caustic does not trace polarisation"),
                ("pplastic", "caustic does not trace polarisation"),
                ("circular", "caustic does not trace polarisation"),
            ],
        )?;
        let nested: &[&str] = if ["twosided", "blendbsdf", "mask"].contains(&kind) {
            &["bsdf"]
        } else {
            &[]
        };
        let props = Props::read(el, nested)?;
        let material = match kind {
            "diffuse" => Material::Diffuse(Diffuse {
                reflectance: reflectance(&props, "reflectance", 0.5)?,
                two_sided: false,
            }),
            "dielectric" => {
                let int_ior = ior(&props, "int_ior", "bk7")?;
                let ext_ior = ior(&props, "ext_ior", "air")?;
                Material::Dielectric(Dielectric {
                    int_ior,
                    ext_ior,
                    absorption: Rgb::ZERO,
                    specular_reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                    specular_transmittance: reflectance(&props, "specular_transmittance", 1.0)?,
                })
            }
            "thindielectric" => Material::ThinDielectric(ThinDielectric {
                eta: ior(&props, "int_ior", "bk7")? / ior(&props, "ext_ior", "air")?,
                specular_reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                specular_transmittance: reflectance(&props, "specular_transmittance", 1.0)?,
            }),
            "roughdielectric" => {
                let (int_ior, _) = ior_given(&props, "int_ior", "bk7")?;
                let (ext_ior, _) = ior_given(&props, "ext_ior", "air")?;
                if int_ior == ext_ior {
                    let loc = props
                        .value("int_ior")
                        .or(props.value("ext_ior"))
                        .map_or_else(|| props.missing("float", "int_ior"), |p| p.loc());
                    return Err(loc.problem(format!(
                        "the interior and exterior indices of refraction must differ (both \
                         {int_ior}), as Mitsuba requires"
                    )));
                }
                Material::RoughDielectric(RoughDielectric {
                    distribution: self.distribution(&props, false)?,
                    eta: int_ior / ext_ior,
                    specular_reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                    specular_transmittance: reflectance(&props, "specular_transmittance", 1.0)?,
                    absorption: Rgb::ZERO,
                })
            }
            "conductor" => Material::Conductor(Conductor {
                complex_ior: complex_ior(&props)?,
                reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                two_sided: false,
            }),
            "roughconductor" => {
                let (eta, k) = complex_ior(&props)?.unwrap_or((Rgb::ZERO, Rgb::ONE));
                Material::RoughConductor(RoughConductor {
                    distribution: self.distribution(&props, false)?,
                    eta,
                    k,
                    specular_reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                })
            }
            "plastic" | "roughplastic" => {
                let int_ior = ior(&props, "int_ior", "polypropylene")?;
                let ext_ior = ior(&props, "ext_ior", "air")?;
                let diffuse = reflectance(&props, "diffuse_reflectance", 0.5)?;
                let specular = reflectance(&props, "specular_reflectance", 1.0)?;
                let nonlinear = props.boolean("nonlinear")?.is_some_and(|(b, _)| b);
                if kind == "plastic" {
                    Material::Plastic(Plastic::new(
                        diffuse,
                        specular,
                        int_ior / ext_ior,
                        nonlinear,
                    ))
                } else {
                    if int_ior == ext_ior {
                        return Err(props
                            .value("int_ior")
                            .map_or_else(|| props.missing("float", "int_ior"), |p| p.loc())
                            .problem(format!(
                                "the interior and exterior indices of refraction must differ \
                                 (both {int_ior}), as Mitsuba requires"
                            )));
                    }
                    Material::RoughPlastic(Box::new(RoughPlastic::new(
                        self.distribution(&props, true)?,
                        diffuse,
                        specular,
                        int_ior / ext_ior,
                        nonlinear,
                    )))
                }
            }
            "principled" => Material::Principled(Box::new(principled(&props)?)),
            "blendbsdf" => {
                let weight = match props.float("weight")? {
                    Some((w, loc)) => check(w, &loc, |w| (0.0..=1.0).contains(&w), "in [0, 1]")?,
                    None => {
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
                Material::Blend(Box::new(Blend {
                    weight,
                    first: self.nested_material(first)?,
                    second: self.nested_material(second)?,
                }))
            }
            "mask" => {
                let opacity = match props.float("opacity")? {
                    Some((o, loc)) => check(o, &loc, |o| (0.0..=1.0).contains(&o), "in [0, 1]")?,
                    None => 0.5,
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
                Material::Mask(Box::new(Mask {
                    opacity,
                    material: self.nested_material(inner)?,
                }))
            }
            _ => self.two_sided(&el, &props)?,
        };
        props.finish()?;
        Ok(material)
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
                reflectance: Rgb::splat(0.5),
                two_sided: false,
            }));
            self.materials.len() - 1
        })
    }
}

/// Mitsuba's `principled`: every parameter a number in [0, 1] but `eta` (or `specular`, never
/// both) and the sampling rates; a part is switched on when its parameter is given and not 0.
fn principled(props: &Props) -> Read<Principled> {
    let fraction = |name: &'static str, default: f32| -> Read<(f32, bool)> {
        match props.float(name)? {
            None => Ok((default, false)),
            Some((v, loc)) => Ok((
                check(v, &loc, |v| (0.0..=1.0).contains(&v), "in [0, 1]")?,
                v != 0.0,
            )),
        }
    };
    let rate = |name: &'static str| -> Read<f32> {
        match props.float(name)? {
            None => Ok(1.0),
            Some((v, loc)) => check(v, &loc, |v| v >= 0.0, "at least 0"),
        }
    };
    let base_color = reflectance(props, "base_color", 0.5)?;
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
    let eta_given = props.float("eta")?;
    let specular_given = props.float("specular")?;
    let eta = match (eta_given, specular_given) {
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
        base_color,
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
