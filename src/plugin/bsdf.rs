//! The BSDF plugins by name: each type's parameter table and constructor (in its file of
//! `src/bsdf/`), and the one dispatch from a description to a [`Material`] that both scene
//! formats call.

use super::{Nested, Properties, Read};
use crate::bsdf;
use crate::material::{
    Blend, Conductor, Dielectric, Diffuse, Mask, Material, Plastic, Principled, PrincipledThin,
    RoughConductor, RoughDielectric, RoughPlastic, ThinDielectric, TwoSided,
};

/// The BSDF types both formats read, in the order messages list them, each with its
/// parameter table ([`super::parameters`]). (Mitsuba's `normalmap` and `bumpmap`, which take textures of any name,
/// are the Mitsuba reader's own.)
pub const TYPES: &[(&str, &str)] = &[
    ("diffuse", bsdf::diffuse::PARAMETERS),
    ("dielectric", bsdf::dielectric::PARAMETERS),
    ("thindielectric", bsdf::thin_dielectric::PARAMETERS),
    ("roughdielectric", bsdf::rough_dielectric::PARAMETERS),
    ("conductor", bsdf::conductor::PARAMETERS),
    ("roughconductor", bsdf::rough_conductor::PARAMETERS),
    ("plastic", bsdf::plastic::PARAMETERS),
    ("roughplastic", bsdf::rough_plastic::PARAMETERS),
    ("principled", bsdf::principled::PARAMETERS),
    ("principledthin", bsdf::principled_thin::PARAMETERS),
    ("blendbsdf", bsdf::blend::PARAMETERS),
    ("mask", bsdf::mask::PARAMETERS),
    ("twosided", bsdf::two_sided::PARAMETERS),
];

/// The types of [`TYPES`] made of other materials.
pub const COMPOSITES: &[&str] = &["blendbsdf", "mask", "twosided"];

/// The parameter table of BSDF type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    TYPES.iter().find(|(n, _)| *n == name).map(|&(_, t)| t)
}

/// The material a BSDF description gives, with the materials nested in it (for the
/// [`COMPOSITES`]; none for the others): its parameters are checked against its type's table,
/// read by its constructor, and any left unread is an error.
///
/// # Panics
/// If the description's type is not one of [`TYPES`]: the front-end checks that first.
pub fn material(p: &Properties, nested: Vec<Nested<Material>>) -> Read<Material> {
    let table =
        parameters(&p.type_name).unwrap_or_else(|| panic!("{:?} is not a BSDF type", p.type_name));
    p.check_known(table)?;
    debug_assert!(nested.is_empty() || COMPOSITES.contains(&p.type_name.as_str()));
    let material = match p.type_name.as_str() {
        "diffuse" => Material::Diffuse(Diffuse::from_properties(p)?),
        "dielectric" => Material::Dielectric(Dielectric::from_properties(p)?),
        "thindielectric" => Material::ThinDielectric(ThinDielectric::from_properties(p)?),
        "roughdielectric" => Material::RoughDielectric(RoughDielectric::from_properties(p)?),
        "conductor" => Material::Conductor(Conductor::from_properties(p)?),
        "roughconductor" => Material::RoughConductor(RoughConductor::from_properties(p)?),
        "plastic" => Material::Plastic(Plastic::from_properties(p)?),
        "roughplastic" => Material::RoughPlastic(Box::new(RoughPlastic::from_properties(p)?)),
        "principled" => Material::Principled(Box::new(Principled::from_properties(p)?)),
        "principledthin" => Material::PrincipledThin(Box::new(PrincipledThin::from_properties(p)?)),
        "blendbsdf" => Material::Blend(Box::new(Blend::from_properties(p, nested)?)),
        "mask" => Material::Mask(Box::new(Mask::from_properties(p, nested)?)),
        _ => TwoSided::material_from_properties(p, nested)?,
    };
    p.finish()?;
    Ok(material)
}
