//! `<bsdf>`: Mitsuba's materials as caustic's, and the named indices of refraction.

use super::document::MAX_NESTING;
use super::xml::{El, Props, Read, Val, did_you_mean, quoted};
use super::{Reader, check, plugin_type};
use crate::color::Rgb;
use crate::material::{Conductor, Dielectric, Diffuse, Material};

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

impl Reader {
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
        let rough = "caustic's surfaces are smooth";
        let kind = plugin_type(
            &el,
            "bsdf",
            &["diffuse", "dielectric", "conductor", "twosided"],
            &[
                (
                    "thindielectric",
                    "a thin sheet has no inside, and caustic's dielectrics refract into a volume; \
                     model the sheet as a thin closed shape with a \"dielectric\"",
                ),
                ("roughdielectric", rough),
                ("roughconductor", rough),
                ("plastic", "caustic has no layered materials"),
                ("roughplastic", "caustic has no layered materials"),
                ("principled", "caustic has no layered materials"),
                ("principledthin", "caustic has no layered materials"),
                ("blendbsdf", "caustic does not mix materials"),
                ("mask", "caustic has no opacity masks"),
                ("bumpmap", "caustic has no textures"),
                ("normalmap", "caustic has no textures"),
                ("null", "caustic has no invisible surfaces"),
                ("measured", "caustic has no measured materials"),
                ("hair", "caustic has no hair"),
                ("polarizer", "caustic does not trace polarisation"),
                ("retarder", "caustic does not trace polarisation"),
                ("pplastic", "caustic does not trace polarisation"),
                ("circular", "caustic does not trace polarisation"),
            ],
        )?;
        let nested: &[&str] = if kind == "twosided" { &["bsdf"] } else { &[] };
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
            "conductor" => {
                if let Some((m, loc)) = props.string("material")? {
                    if m != "none" {
                        return Err(loc.problem(format!(
                            "only `material` = \"none\" (a perfect mirror, tinted by \
                             `specular_reflectance`) is supported, found {m:?}: caustic has no \
                             tables of complex indices of refraction"
                        )));
                    }
                }
                if let Some(p) = props.value("eta").or(props.value("k")) {
                    return Err(p.el.problem(format!(
                        "conductor `{}` is not supported: caustic's conductor is a perfect \
                         mirror (material \"none\") tinted by `specular_reflectance`",
                        p.name
                    )));
                }
                Material::Conductor(Conductor {
                    reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                    complex_ior: None,
                    two_sided: false,
                })
            }
            _ => {
                let inner = match props.nested.as_slice() {
                    [] => {
                        return Err(
                            el.problem("a \"twosided\" <bsdf> needs the <bsdf> it makes two-sided")
                        );
                    }
                    [one] => *one,
                    [_, second, ..] => {
                        return Err(second.site.problem(
                            "a \"twosided\" <bsdf> with different front and back materials is not \
                             supported: give one nested <bsdf>",
                        ));
                    }
                };
                let material = if inner.site.tag() == "ref" {
                    let index = self.bsdf(inner.obj)?;
                    self.materials[index].clone()
                } else {
                    self.bsdf_material(inner.obj)?
                };
                match material {
                    Material::Diffuse(d) => Material::Diffuse(Diffuse {
                        two_sided: true,
                        ..d
                    }),
                    Material::Conductor(c) => Material::Conductor(Conductor {
                        two_sided: true,
                        ..c
                    }),
                    Material::Dielectric(_) => {
                        return Err(inner.site.problem(
                            "a \"twosided\" <bsdf> cannot hold a \"dielectric\", which already \
                             acts on both sides",
                        ));
                    }
                    Material::Classic(_) => {
                        unreachable!("Mitsuba scenes have no classic materials")
                    }
                    other => Material::TwoSided(Box::new(crate::material::TwoSided::both(other))),
                }
            }
        };
        props.finish()?;
        Ok(material)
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
