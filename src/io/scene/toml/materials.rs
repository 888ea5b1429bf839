//! `[materials.NAME]`: the classic material and every physically based one, with the parameter
//! names of Mitsuba 3's plugins (`docs/scene-format.md` lists them). Materials made of others
//! (`blendbsdf`, `mask`, `twosided`) name them: `bsdfs = ["a", "b"]`, `bsdf = "a"`, in any order
//! in the file; a material that contains itself is an error.

use super::{At, DeValue, Problem, Read, Schema, Table, Value, child, describe, list, tag};
use crate::bsdf::principled::eta_from_specular;
use crate::color::Rgb;
use crate::io::scene::mitsuba::NAMED_IORS;
use crate::io::scene::suggest::did_you_mean;
use crate::material::{
    Blend, ClassicMaterial, Conductor, Dielectric, Diffuse, Mask, Material, Microfacet,
    MicrofacetKind, Plastic, Principled, PrincipledParts, PrincipledThin, RoughConductor,
    RoughDielectric, RoughPlastic, ThinDielectric, ThinParts, ThinSamplingRates, TwoSided,
};
use crate::spectrum::NamedConductor;
use crate::texture::ColorValue;
use std::collections::HashMap;

const MATERIAL: Schema = Schema {
    name: "a classic material",
    fields: &[
        "type",
        "color",
        "ambient",
        "diffuse",
        "specular",
        "specular_exponent",
        "reflectivity",
        "transparency",
        "refractive_index",
    ],
};
const DIFFUSE: Schema = Schema {
    name: "a diffuse material",
    fields: &["type", "reflectance", "two_sided"],
};
const DIELECTRIC: Schema = Schema {
    name: "a dielectric material",
    fields: &[
        "type",
        "int_ior",
        "ext_ior",
        "absorption",
        "specular_reflectance",
        "specular_transmittance",
    ],
};
const THIN_DIELECTRIC: Schema = Schema {
    name: "a thindielectric material",
    fields: &[
        "type",
        "int_ior",
        "ext_ior",
        "specular_reflectance",
        "specular_transmittance",
    ],
};
const ROUGH_DIELECTRIC: Schema = Schema {
    name: "a roughdielectric material",
    fields: &[
        "type",
        "int_ior",
        "ext_ior",
        "absorption",
        "specular_reflectance",
        "specular_transmittance",
        "distribution",
        "alpha",
        "alpha_u",
        "alpha_v",
        "sample_visible",
    ],
};
const CONDUCTOR: Schema = Schema {
    name: "a conductor material",
    fields: &["type", "reflectance", "material", "eta", "k", "two_sided"],
};
const ROUGH_CONDUCTOR: Schema = Schema {
    name: "a roughconductor material",
    fields: &[
        "type",
        "specular_reflectance",
        "material",
        "eta",
        "k",
        "distribution",
        "alpha",
        "alpha_u",
        "alpha_v",
        "sample_visible",
    ],
};
const PLASTIC: Schema = Schema {
    name: "a plastic material",
    fields: &[
        "type",
        "diffuse_reflectance",
        "specular_reflectance",
        "int_ior",
        "ext_ior",
        "nonlinear",
    ],
};
const ROUGH_PLASTIC: Schema = Schema {
    name: "a roughplastic material",
    fields: &[
        "type",
        "diffuse_reflectance",
        "specular_reflectance",
        "int_ior",
        "ext_ior",
        "nonlinear",
        "distribution",
        "alpha",
        "sample_visible",
    ],
};
const PRINCIPLED: Schema = Schema {
    name: "a principled material",
    fields: &[
        "type",
        "base_color",
        "roughness",
        "anisotropic",
        "metallic",
        "spec_trans",
        "eta",
        "specular",
        "spec_tint",
        "sheen",
        "sheen_tint",
        "flatness",
        "clearcoat",
        "clearcoat_gloss",
        "diffuse_reflectance_sampling_rate",
        "main_specular_sampling_rate",
        "clearcoat_sampling_rate",
    ],
};
const PRINCIPLED_THIN: Schema = Schema {
    name: "a principledthin material",
    fields: &[
        "type",
        "base_color",
        "roughness",
        "anisotropic",
        "spec_trans",
        "eta",
        "spec_tint",
        "sheen",
        "sheen_tint",
        "flatness",
        "diff_trans",
        "specular_reflectance_sampling_rate",
        "specular_transmittance_sampling_rate",
        "diffuse_reflectance_sampling_rate",
        "diffuse_transmittance_sampling_rate",
    ],
};
const BLEND: Schema = Schema {
    name: "a blendbsdf material",
    fields: &["type", "weight", "bsdfs"],
};
const MASK: Schema = Schema {
    name: "a mask material",
    fields: &["type", "opacity", "bsdf"],
};
const TWO_SIDED: Schema = Schema {
    name: "a twosided material",
    fields: &["type", "bsdf", "bsdfs"],
};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MaterialKind {
    Classic,
    Diffuse,
    Dielectric,
    ThinDielectric,
    RoughDielectric,
    Conductor,
    RoughConductor,
    Plastic,
    RoughPlastic,
    Principled,
    PrincipledThin,
    Blend,
    Mask,
    TwoSided,
}

const MATERIAL_KINDS: &[(&str, MaterialKind)] = &[
    ("classic", MaterialKind::Classic),
    ("diffuse", MaterialKind::Diffuse),
    ("dielectric", MaterialKind::Dielectric),
    ("thindielectric", MaterialKind::ThinDielectric),
    ("roughdielectric", MaterialKind::RoughDielectric),
    ("conductor", MaterialKind::Conductor),
    ("roughconductor", MaterialKind::RoughConductor),
    ("plastic", MaterialKind::Plastic),
    ("roughplastic", MaterialKind::RoughPlastic),
    ("principled", MaterialKind::Principled),
    ("principledthin", MaterialKind::PrincipledThin),
    ("blendbsdf", MaterialKind::Blend),
    ("mask", MaterialKind::Mask),
    ("twosided", MaterialKind::TwoSided),
];

impl MaterialKind {
    /// The fields a material of this kind may have.
    fn schema(self) -> &'static Schema {
        match self {
            MaterialKind::Classic => &MATERIAL,
            MaterialKind::Diffuse => &DIFFUSE,
            MaterialKind::Dielectric => &DIELECTRIC,
            MaterialKind::ThinDielectric => &THIN_DIELECTRIC,
            MaterialKind::RoughDielectric => &ROUGH_DIELECTRIC,
            MaterialKind::Conductor => &CONDUCTOR,
            MaterialKind::RoughConductor => &ROUGH_CONDUCTOR,
            MaterialKind::Plastic => &PLASTIC,
            MaterialKind::RoughPlastic => &ROUGH_PLASTIC,
            MaterialKind::Principled => &PRINCIPLED,
            MaterialKind::PrincipledThin => &PRINCIPLED_THIN,
            MaterialKind::Blend => &BLEND,
            MaterialKind::Mask => &MASK,
            MaterialKind::TwoSided => &TWO_SIDED,
        }
    }
}

/// A material of a `kind` that names no other material (all but blend, mask and twosided),
/// read from its table `t`; it needs none of the others, so it is read on its own.
fn plain_material(kind: MaterialKind, t: &Table) -> Read<Material> {
    Ok(match kind {
        MaterialKind::Classic => read_classic_material(t)?,
        MaterialKind::Diffuse => Material::Diffuse(Diffuse {
            reflectance: albedo(t, "reflectance", [0.5; 3])?,
            two_sided: t.boolean("two_sided", false)?,
        }),
        MaterialKind::Conductor => Material::Conductor(Conductor {
            reflectance: albedo(t, "reflectance", [1.0; 3])?,
            complex_ior: complex_ior(t)?,
            two_sided: t.boolean("two_sided", false)?,
        }),
        MaterialKind::RoughConductor => {
            let (eta, k) = complex_ior(t)?.unwrap_or((Rgb::ZERO.into(), Rgb::ONE.into()));
            Material::RoughConductor(RoughConductor {
                distribution: distribution(t, false)?.into(),
                eta,
                k,
                specular_reflectance: albedo(t, "specular_reflectance", [1.0; 3])?,
            })
        }
        MaterialKind::Dielectric => Material::Dielectric(Dielectric {
            int_ior: ior(t, "int_ior", 1.5)?,
            ext_ior: ior(t, "ext_ior", 1.0)?,
            absorption: t.color("absorption", [0.0; 3])?,
            specular_reflectance: albedo(t, "specular_reflectance", [1.0; 3])?,
            specular_transmittance: albedo(t, "specular_transmittance", [1.0; 3])?,
        }),
        MaterialKind::ThinDielectric => Material::ThinDielectric(ThinDielectric {
            eta: ior(t, "int_ior", 1.5)? / ior(t, "ext_ior", 1.0)?,
            specular_reflectance: albedo(t, "specular_reflectance", [1.0; 3])?,
            specular_transmittance: albedo(t, "specular_transmittance", [1.0; 3])?,
        }),
        MaterialKind::RoughDielectric => {
            let eta = relative_ior(t, 1.5)?;
            Material::RoughDielectric(RoughDielectric {
                distribution: distribution(t, false)?.into(),
                eta,
                specular_reflectance: albedo(t, "specular_reflectance", [1.0; 3])?,
                specular_transmittance: albedo(t, "specular_transmittance", [1.0; 3])?,
                absorption: t.color("absorption", [0.0; 3])?,
            })
        }
        MaterialKind::Plastic => Material::Plastic(Plastic::new(
            albedo(t, "diffuse_reflectance", [0.5; 3])?,
            albedo(t, "specular_reflectance", [1.0; 3])?,
            ior(t, "int_ior", 1.49)? / ior(t, "ext_ior", 1.0)?,
            t.boolean("nonlinear", false)?,
        )),
        MaterialKind::RoughPlastic => Material::RoughPlastic(Box::new(RoughPlastic::new(
            distribution(t, true)?,
            albedo(t, "diffuse_reflectance", [0.5; 3])?,
            albedo(t, "specular_reflectance", [1.0; 3])?,
            relative_ior(t, 1.49)?,
            t.boolean("nonlinear", false)?,
        ))),
        MaterialKind::Principled => Material::Principled(Box::new(principled(t)?)),
        MaterialKind::PrincipledThin => Material::PrincipledThin(Box::new(principled_thin(t)?)),
        MaterialKind::Blend | MaterialKind::Mask | MaterialKind::TwoSided => {
            unreachable!("{kind:?} names other materials: Materials::read reads it")
        }
    })
}

/// The materials, and the index of each by name.
pub(super) fn read_materials<'a>(
    root: &Table<'a, '_>,
) -> Read<(Vec<Material>, HashMap<&'a str, usize>)> {
    let mut materials = Vec::new();
    let mut index = HashMap::new();
    let Some(value) = root.get("materials") else {
        return Ok((materials, index));
    };
    let DeValue::Table(entries) = value.get_ref() else {
        return Err(root.at("materials").problem(format!(
            "expected a table of named materials ([materials.NAME] sections), found {}",
            describe(value.get_ref())
        )));
    };
    let mut entries: Vec<_> = entries.iter().collect();
    entries.sort_by_key(|(key, _)| key.span().start);
    if let Some((key, _)) = entries.get(super::MAX_MATERIALS) {
        return Err(Problem {
            span: key.span(),
            field: child("materials", key.get_ref()),
            message: format!(
                "more than {} materials, the most a scene may have (the limit of the format)",
                super::grouped(super::MAX_MATERIALS)
            ),
        });
    }
    let by_name: HashMap<&'a str, &'a Value<'_>> = entries
        .iter()
        .map(|(key, value)| {
            let name: &'a str = key.get_ref();
            (name, *value)
        })
        .collect();
    let mut reader = Materials {
        by_name,
        done: HashMap::new(),
        reading: Vec::new(),
    };
    for (key, _) in entries {
        let name: &'a str = key.get_ref();
        let material = reader.material(name)?;
        index.insert(name, materials.len());
        materials.push(material);
    }
    Ok((materials, index))
}

/// Materials being read, each once, in whatever order they refer to each other.
struct Materials<'a, 'i> {
    by_name: HashMap<&'a str, &'a Value<'i>>,
    done: HashMap<&'a str, Material>,
    /// The chain of materials being read, to catch one that contains itself.
    reading: Vec<&'a str>,
}

impl<'a, 'i> Materials<'a, 'i> {
    fn material(&mut self, name: &'a str) -> Read<Material> {
        if let Some(m) = self.done.get(name) {
            return Ok(m.clone());
        }
        let value = self.by_name[name];
        let path = child("materials", name);
        self.reading.push(name);
        let material = self.read(value, path)?;
        self.reading.pop();
        self.done.insert(name, material.clone());
        Ok(material)
    }

    /// The material a `bsdf`/`bsdfs` entry at `at` names.
    fn named(&mut self, name: &str, at: &At) -> Read<Material> {
        let Some((&key, _)) = self.by_name.get_key_value(name) else {
            let names = self.by_name.keys().copied();
            return Err(at.problem(format!(
                "no material named {name:?}{}; [materials] defines {}",
                did_you_mean(name, names.clone(), "\""),
                list(sorted(names), "\"")
            )));
        };
        if self.reading.contains(&key) {
            return Err(at.problem(format!(
                "material {name:?} contains itself (through {})",
                self.reading.join(" → ")
            )));
        }
        self.material(key)
    }

    /// The material of the `[materials]` entry `value` at `path`: a classic one unless it
    /// names a `type`, read as that type's schema.
    fn read(&mut self, value: &'a Value<'i>, path: String) -> Read<Material> {
        let kind = match value.get_ref() {
            DeValue::Table(entries) if entries.get("type").is_some() => {
                tag(value, &path, "material", MATERIAL_KINDS)?
            }
            _ => MaterialKind::Classic,
        };
        let t = Table::new(value, path, kind.schema())?;
        match kind {
            MaterialKind::Blend => self.blend(&t),
            MaterialKind::Mask => self.mask(&t),
            MaterialKind::TwoSided => self.two_sided(&t),
            _ => plain_material(kind, &t),
        }
    }

    /// A `blendbsdf`: the `weight` of the second of the two materials it names in `bsdfs`.
    fn blend(&mut self, t: &Table<'a, 'i>) -> Read<Material> {
        let weight = t
            .number("weight", None)?
            .check(|w| (0.0..=1.0).contains(&w), "between 0 and 1")?;
        let names = self.names(t, "bsdfs", 2..=2)?;
        Ok(Material::Blend(Box::new(Blend {
            weight: weight.into(),
            first: self.named(names[0].0, &names[0].1)?,
            second: self.named(names[1].0, &names[1].1)?,
        })))
    }

    /// A `mask`: the material named by `bsdf` under an `opacity` (default 0.5).
    fn mask(&mut self, t: &Table<'a, 'i>) -> Read<Material> {
        let opacity = t
            .number("opacity", Some(0.5))?
            .check(|o| (0.0..=1.0).contains(&o), "between 0 and 1")?;
        let Some(name) = t.text("bsdf")? else {
            return Err(t.missing("bsdf", "the name of the material it masks"));
        };
        Ok(Material::Mask(Box::new(Mask {
            opacity: opacity.into(),
            material: self.named(name.value, &name.at)?,
        })))
    }

    /// A `twosided`: one material (`bsdf`) on both sides or two (`bsdfs`, front and back),
    /// each reflecting only, since a transmitting one already has two sides.
    fn two_sided(&mut self, t: &Table<'a, 'i>) -> Read<Material> {
        let names = match (t.text("bsdf")?, t.has("bsdfs")) {
            (Some(one), false) => vec![(one.value, one.at)],
            (None, true) => self.names(t, "bsdfs", 1..=2)?,
            (Some(_), true) => {
                return Err(t.at("bsdfs").problem(
                    "give either `bsdf` (one material for both sides) or `bsdfs` \
                     (front and back), not both",
                ));
            }
            (None, false) => {
                return Err(t.missing(
                    "bsdf",
                    "the name of the material for both sides (or `bsdfs`, front and back)",
                ));
            }
        };
        let mut sides = Vec::new();
        for (name, at) in &names {
            let m = self.named(name, at)?;
            if m.is_transmissive() {
                return Err(at.problem(format!(
                    "material {name:?} transmits light, so it already has two sides: \
                     a twosided material holds only reflecting ones"
                )));
            }
            sides.push(m);
        }
        let back = (sides.len() == 2).then(|| sides.pop()).flatten();
        let front = sides.pop().expect("one name at least");
        Ok(match back {
            Some(back) => Material::TwoSided(Box::new(TwoSided { front, back })),
            None => Material::TwoSided(Box::new(TwoSided::both(front))),
        })
    }

    /// The array of material names `field`, of a length in `count`.
    fn names(
        &self,
        t: &Table<'a, 'i>,
        field: &str,
        count: std::ops::RangeInclusive<usize>,
    ) -> Read<Vec<(&'a str, At)>> {
        let expected = if count.start() == count.end() {
            format!("an array of {} material names", count.start())
        } else {
            format!(
                "an array of {} to {} material names",
                count.start(),
                count.end()
            )
        };
        let Some(value) = t.get(field) else {
            return Err(t.missing(field, &expected));
        };
        let at = t.at(field);
        let DeValue::Array(items) = value.get_ref() else {
            return Err(at.problem(format!(
                "expected {expected}, found {}",
                describe(value.get_ref())
            )));
        };
        if !count.contains(&items.len()) {
            return Err(at.problem(format!("expected {expected}, found {}", items.len())));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let item_at = At {
                    field: format!("{}[{i}]", at.field),
                    span: item.span(),
                };
                match item.get_ref() {
                    DeValue::String(s) => Ok((s.as_ref(), item_at)),
                    other => Err(item_at.problem(format!(
                        "expected a material name, found {}",
                        describe(other)
                    ))),
                }
            })
            .collect()
    }
}

/// Names in order, for messages.
fn sorted<'k>(names: impl Iterator<Item = &'k str>) -> Vec<&'k str> {
    let mut v: Vec<&str> = names.collect();
    v.sort_unstable();
    v
}

/// An index of refraction: a number of at least 1, or one of Mitsuba's named ones
/// (`"bk7"`, `"water"`...).
fn ior(t: &Table, field: &str, default: f32) -> Read<f32> {
    if let Some(text) = t.text(field).ok().flatten() {
        let lower = text.value.to_ascii_lowercase();
        return NAMED_IORS
            .iter()
            .find(|(n, _)| *n == lower)
            .map(|&(_, v)| v)
            .ok_or_else(|| {
                let names = NAMED_IORS.iter().map(|(n, _)| *n);
                text.at.problem(format!(
                    "unknown material {:?}{}; the named indices are {}, or give a number",
                    text.value,
                    did_you_mean(&lower, names.clone(), "\""),
                    list(names, "\"")
                ))
            });
    }
    t.number(field, Some(default))?
        .check(|n| n >= 1.0, "at least 1 (the index of a vacuum)")
}

/// `int_ior / ext_ior`, which must differ from 1 (a rough interface between equal media would
/// divide by zero, and Mitsuba refuses it).
fn relative_ior(t: &Table, default_int: f32) -> Read<f32> {
    let int = ior(t, "int_ior", default_int)?;
    let ext = ior(t, "ext_ior", 1.0)?;
    if int == ext {
        return Err(t.at("int_ior").problem(format!(
            "`int_ior` and `ext_ior` must differ (both are {int})"
        )));
    }
    Ok(int / ext)
}

/// A conductor's complex index: `material` (one of Mitsuba's named conductors, or `"none"`,
/// a perfect mirror) or `eta` and `k`, not both; `None` for a perfect mirror.
fn complex_ior(t: &Table) -> Read<Option<(ColorValue, ColorValue)>> {
    let material = t.text("material")?;
    let given = t.has("eta") || t.has("k");
    match material {
        Some(m) if m.value != "none" => {
            if given {
                let field = if t.has("eta") { "eta" } else { "k" };
                return Err(t.at(field).problem(format!(
                    "give either `material` ({:?}) or `eta` and `k`, not both",
                    m.value
                )));
            }
            NamedConductor::find(m.value)
                .map(|c| {
                    let (eta, k) = c.rgb();
                    Some((eta.into(), k.into()))
                })
                .ok_or_else(|| {
                    m.at.problem(format!(
                        "unknown conductor {:?}{}; the named conductors are {}, or \"none\"",
                        m.value,
                        did_you_mean(m.value, NamedConductor::names(), "\""),
                        list(NamedConductor::names(), "\"")
                    ))
                })
        }
        _ if !given => Ok(None),
        _ => Ok(Some((
            t.color("eta", [0.0; 3])?.into(),
            t.color("k", [1.0; 3])?.into(),
        ))),
    }
}

/// A microfacet distribution: `distribution` ("beckmann" or "ggx"), `alpha` or both `alpha_u`
/// and `alpha_v`, `sample_visible`.
fn distribution(t: &Table, isotropic_only: bool) -> Read<Microfacet> {
    let kind = match t.text("distribution")? {
        None => MicrofacetKind::Beckmann,
        Some(d) => MicrofacetKind::from_name(d.value).ok_or_else(|| {
            d.at.problem(format!(
                "unknown distribution {:?}{}; expected \"beckmann\" or \"ggx\"",
                d.value,
                did_you_mean(d.value, ["beckmann", "ggx"], "\"")
            ))
        })?,
    };
    let alpha = |field: &str| {
        t.number(field, Some(0.1))?
            .check(|a| a >= 0.0, "at least 0 (a roughness)")
    };
    let (au, av) = if !isotropic_only && (t.has("alpha_u") || t.has("alpha_v")) {
        if t.has("alpha") {
            return Err(t
                .at("alpha")
                .problem("give either `alpha` or `alpha_u` and `alpha_v`, not both"));
        }
        for (field, other) in [("alpha_u", "alpha_v"), ("alpha_v", "alpha_u")] {
            if !t.has(field) {
                return Err(t
                    .at(other)
                    .problem(format!("`{other}` needs `{field}` too")));
            }
        }
        (alpha("alpha_u")?, alpha("alpha_v")?)
    } else {
        let a = alpha("alpha")?;
        (a, a)
    };
    Ok(Microfacet {
        sample_visible: t.boolean("sample_visible", true)?,
        ..Microfacet::new(kind, au, av)
    })
}

/// Mitsuba's principled parameters; a part is on when its field is given and not 0.
fn principled(t: &Table) -> Read<Principled> {
    let fraction = |field: &str, default: f32| -> Read<(f32, bool)> {
        let v = t
            .number(field, Some(default))?
            .check(|v| (0.0..=1.0).contains(&v), "between 0 and 1")?;
        Ok((v, t.has(field) && v != 0.0))
    };
    let rate = |field: &str| {
        t.number(field, Some(1.0))?
            .check(|v| v >= 0.0, "at least 0")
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
    let eta = match (t.has("eta"), t.has("specular")) {
        (true, true) => {
            return Err(t
                .at("specular")
                .problem("give either `eta` or `specular` (which sets eta), not both"));
        }
        (true, false) => {
            let eta = t
                .number("eta", None)?
                .check(|e| e > 0.0, "greater than 0")?;
            if has_spec_trans && eta == 1.0 {
                1.001
            } else {
                eta
            }
        }
        (false, _) => {
            let (specular, _) = fraction("specular", 0.5)?;
            eta_from_specular(if has_spec_trans && specular == 0.0 {
                1e-3
            } else {
                specular
            })
        }
    };
    Ok(Principled {
        base_color: albedo(t, "base_color", [0.5; 3])?,
        roughness: roughness.into(),
        anisotropic: anisotropic.into(),
        metallic: metallic.into(),
        spec_trans: spec_trans.into(),
        eta,
        spec_tint: spec_tint.into(),
        sheen: sheen.into(),
        sheen_tint: sheen_tint.into(),
        flatness: flatness.into(),
        clearcoat: clearcoat.into(),
        clearcoat_gloss: clearcoat_gloss.into(),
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

/// Mitsuba's principledthin parameters, with its defaults and ranges (as the Mitsuba reader
/// has them); a part is on when its field is given and not 0.
fn principled_thin(t: &Table) -> Read<PrincipledThin> {
    let ranged = |field: &str, default: f32, high: f32| -> Read<(f32, bool)> {
        let v = t.number(field, Some(default))?.check(
            |v| (0.0..=high).contains(&v),
            &format!("between 0 and {high}"),
        )?;
        Ok((v, t.has(field) && v != 0.0))
    };
    let rate = |field: &str| {
        t.number(field, Some(1.0))?
            .check(|v| v >= 0.0, "at least 0")
    };
    let (roughness, _) = ranged("roughness", 0.5, 1.0)?;
    let (anisotropic, has_anisotropic) = ranged("anisotropic", 0.0, 1.0)?;
    let (spec_trans, has_spec_trans) = ranged("spec_trans", 0.0, 1.0)?;
    let (spec_tint, has_spec_tint) = ranged("spec_tint", 0.0, 1.0)?;
    let (sheen, has_sheen) = ranged("sheen", 0.0, 1.0)?;
    let (sheen_tint, has_sheen_tint) = ranged("sheen_tint", 0.0, 1.0)?;
    let (flatness, has_flatness) = ranged("flatness", 0.0, 1.0)?;
    let (diff_trans, has_diff_trans) = ranged("diff_trans", 0.0, 2.0)?;
    let eta = t
        .number("eta", Some(1.5))?
        .check(|e| e > 0.0, "greater than 0")?;
    let rates = ThinSamplingRates {
        spec_reflect: rate("specular_reflectance_sampling_rate")?,
        spec_trans: rate("specular_transmittance_sampling_rate")?,
        diff_reflect: rate("diffuse_reflectance_sampling_rate")?,
        diff_trans: rate("diffuse_transmittance_sampling_rate")?,
    };
    if !rates.samples_a_lobe() {
        return Err(t
            .at("diffuse_reflectance_sampling_rate")
            .problem("the four sampling rates are all 0: no lobe could be sampled"));
    }
    Ok(PrincipledThin {
        base_color: albedo(t, "base_color", [0.5; 3])?,
        roughness: roughness.into(),
        anisotropic: anisotropic.into(),
        spec_trans: spec_trans.into(),
        eta: eta.into(),
        spec_tint: spec_tint.into(),
        sheen: sheen.into(),
        sheen_tint: sheen_tint.into(),
        flatness: flatness.into(),
        diff_trans: diff_trans.into(),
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

/// The fields of a classic (seed) material.
fn read_classic_material(t: &Table) -> Read<Material> {
    let fraction = |field: &str| {
        t.number(field, Some(0.0))?
            .check(|v| (0.0..=1.0).contains(&v), "between 0 and 1")
    };
    let color = t.color("color", [1.0; 3])?;
    let ambient = fraction("ambient")?;
    let diffuse = fraction("diffuse")?;
    let specular = fraction("specular")?;
    let specular_exponent = t
        .number("specular_exponent", Some(32.0))?
        .check(|e| e >= 0.0, "at least 0")?;
    let reflectivity = fraction("reflectivity")?;
    let transparency = fraction("transparency")?;
    if reflectivity + transparency > 1.0 {
        return Err(t.at("transparency").problem(format!(
            "reflectivity + transparency must be at most 1 (they share the light leaving \
             the surface), found {reflectivity} + {transparency}"
        )));
    }
    let refractive_index = t
        .number("refractive_index", Some(1.0))?
        .check(|n| n >= 1.0, "at least 1 (the index of a vacuum)")?;
    Ok(Material::Classic(ClassicMaterial {
        color,
        ambient,
        diffuse,
        specular,
        specular_exponent,
        reflectivity,
        transparency,
        refractive_index,
    }))
}

/// A reflectance: a colour with every channel in [0, 1] (more would create energy).
fn albedo(t: &Table, name: &str, default: [f32; 3]) -> Read<ColorValue> {
    Ok(t.vector(name, Some(default))?
        .check_each(
            |c| (0.0..=1.0).contains(&c),
            "between 0 and 1 (a surface cannot reflect more light than it receives)",
        )?
        .into())
}
