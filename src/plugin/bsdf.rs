//! The BSDF plugins by name: each type's parameter table and constructor (in its file of
//! `src/bsdf/`), and the one dispatch from a description to a [`Material`] that both scene
//! formats call.

use super::{Format, Formats, Kind, Nested, Properties, Read};
use crate::bsdf;
use crate::material::{
    Blend, BumpMap, ClassicMaterial, Conductor, Dielectric, Diffuse, Mask, Material, NormalMap,
    Null, Plastic, Principled, PrincipledThin, RoughConductor, RoughDielectric, RoughPlastic,
    ThinDielectric, TwoSided,
};

/// The BSDF types, in the order messages list them, each with its parameter table
/// ([`super::parameters`]) and the formats that read it.
pub const TYPES: &super::Types = &[
    // The seed's material, TOML's default.
    ("classic", bsdf::classic::PARAMETERS, TOML),
    ("diffuse", bsdf::diffuse::PARAMETERS, BOTH),
    ("dielectric", bsdf::dielectric::PARAMETERS, BOTH),
    ("thindielectric", bsdf::thin_dielectric::PARAMETERS, BOTH),
    ("roughdielectric", bsdf::rough_dielectric::PARAMETERS, BOTH),
    ("conductor", bsdf::conductor::PARAMETERS, BOTH),
    ("roughconductor", bsdf::rough_conductor::PARAMETERS, BOTH),
    ("plastic", bsdf::plastic::PARAMETERS, BOTH),
    ("roughplastic", bsdf::rough_plastic::PARAMETERS, BOTH),
    ("principled", bsdf::principled::PARAMETERS, BOTH),
    ("principledthin", bsdf::principled_thin::PARAMETERS, BOTH),
    ("blendbsdf", bsdf::blend::PARAMETERS, BOTH),
    ("mask", bsdf::mask::PARAMETERS, BOTH),
    ("twosided", bsdf::two_sided::PARAMETERS, BOTH),
    ("null", bsdf::null::PARAMETERS, BOTH),
    // Textures of any name and nested in them: Mitsuba's syntax only.
    ("normalmap", bsdf::normal_map::PARAMETERS, MITSUBA),
    ("bumpmap", bsdf::bump_map::PARAMETERS, MITSUBA),
];

const BOTH: Formats = Formats::Both;
const MITSUBA: Formats = Formats::Only(Format::Mitsuba);
const TOML: Formats = Formats::Only(Format::Toml);

/// The names of the types `format` reads, in [`TYPES`]' order.
pub fn types(format: Format) -> impl Iterator<Item = &'static str> {
    super::type_names(TYPES, format)
}

/// The types of [`TYPES`] made of other materials.
pub const COMPOSITES: &[&str] = &["blendbsdf", "mask", "twosided", "normalmap", "bumpmap"];

/// The parameter table of BSDF type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    super::table_of(TYPES, name)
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
    debug_assert_eq!(p.kind, Kind::Bsdf);
    p.check_known(table)?;
    debug_assert!(nested.is_empty() || COMPOSITES.contains(&p.type_name.as_str()));
    let material = match p.type_name.as_str() {
        "classic" => Material::Classic(ClassicMaterial::from_properties(p)?),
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
        "normalmap" => Material::NormalMap(Box::new(NormalMap::from_properties(p, nested)?)),
        "bumpmap" => Material::BumpMap(Box::new(BumpMap::from_properties(p, nested)?)),
        "null" => Material::Null(Null::from_properties(p)?),
        _ => TwoSided::material_from_properties(p, nested)?,
    };
    p.finish()?;
    Ok(material)
}
