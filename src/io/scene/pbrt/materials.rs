//! `Material`, `MakeNamedMaterial`, `NamedMaterial`: pbrt-v4's materials as caustic's, built by
//! the BSDF plugins' own constructors ([`crate::plugin::bsdf::material`]) from properties
//! under Mitsuba's names, so that a pbrt `dielectric` is exactly the material a Mitsuba
//! `dielectric` is.
//!
//! pbrt's reflecting materials shade both sides of a surface; Mitsuba's (and caustic's) shade
//! the front, so each is wrapped in a `twosided`. pbrt's roughness is remapped to the
//! Trowbridge–Reitz (GGX) α as pbrt remaps it, `α = √roughness`, unless `remaproughness` is
//! false.

use super::params::{ColorParam, Params, unknown_type};
use super::spectra;
use super::state::{Current, Library, Reader, TexValue};
use crate::io::scene::suggest::did_you_mean;
use crate::material::Material;
use crate::plugin::{Format, Kind, Nested, Properties, Property, Read, Site, Value, bsdf};
use crate::spectrum::SpectrumUse;

/// pbrt-v4's material types caustic reads.
const TYPES: &[&str] = &[
    "diffuse",
    "conductor",
    "dielectric",
    "thindielectric",
    "coateddiffuse",
    "mix",
    "interface",
];

/// pbrt-v4's others, and why each is refused.
const REFUSED: &[(&str, &str)] = &[
    (
        "diffusetransmission",
        "caustic has no diffuse transmission BSDF",
    ),
    (
        "coatedconductor",
        "caustic has no coated conductor (a \"conductor\" without its coating is closest)",
    ),
    ("measured", "caustic has no measured BSDFs"),
    ("hair", "caustic has no hair BSDF"),
    ("subsurface", "caustic has no subsurface scattering"),
];

impl Library {
    /// The named material `name`, as `NamedMaterial` sets it.
    pub fn named(&self, name: &str, at: &Site) -> Read<Current> {
        self.named.get(name).map(|(m, _)| *m).ok_or_else(|| {
            at.problem(format!(
                "no material \"{name}\"{} is defined before this (MakeNamedMaterial defines one)",
                did_you_mean(name, self.named.keys().map(String::as_str), "\"")
            ))
        })
    }

    /// Whether material `index` reads a varying texture.
    pub fn is_textured(&self, index: usize) -> bool {
        self.textured[index]
    }

    /// The materials, for the scene.
    pub fn take(&mut self) -> Vec<Material> {
        std::mem::take(&mut self.materials)
    }

    fn push(&mut self, m: Material, textured: bool) -> usize {
        self.materials.push(m);
        self.textured.push(textured);
        self.materials.len() - 1
    }
}

impl Reader {
    /// The material index of the graphics state's material (`None` for an `interface`).
    pub(super) fn current_material(&mut self) -> Option<usize> {
        match self.state.material {
            Some(Current::Index(i)) => Some(i),
            Some(Current::Interface) => None,
            None => Some(*self.materials.default.get_or_insert_with(|| {
                let m = default_diffuse();
                self.materials.materials.push(m);
                self.materials.textured.push(false);
                self.materials.materials.len() - 1
            })),
        }
    }

    /// `MakeNamedMaterial "name" "string type" "..." params`.
    pub(super) fn named_material(&mut self, name: &str, p: &Params, at: &Site) -> Read<()> {
        if let Some((_, first)) = self.materials.named.get(name) {
            return Err(at.problem(format!(
                "the material \"{name}\" is defined twice (first at byte {})",
                first.offset
            )));
        }
        let Some((ty, _)) = p.string("type")? else {
            return Err(p
                .missing("type")
                .problem("a named material needs its \"string type\""));
        };
        let ty = ty.to_string();
        let m = self.material(&ty, p, at)?;
        self.materials
            .named
            .insert(name.to_string(), (m, at.clone()));
        Ok(())
    }

    /// A material of pbrt type `ty` with parameters `p` (a `type` among them, for a named one).
    pub(super) fn material(&mut self, ty: &str, p: &Params, at: &Site) -> Read<Current> {
        if let Some((_, why)) = REFUSED.iter().find(|(n, _)| *n == ty) {
            return Err(at.problem(format!("the material \"{ty}\" is not supported: {why}")));
        }
        if !TYPES.contains(&ty) {
            return Err(unknown_type("material", ty, TYPES, "caustic reads", at));
        }
        let mut known: Vec<&str> = match ty {
            "diffuse" => vec!["reflectance"],
            "conductor" => vec![
                "eta",
                "k",
                "reflectance",
                "roughness",
                "uroughness",
                "vroughness",
                "remaproughness",
            ],
            "dielectric" | "thindielectric" => {
                vec![
                    "eta",
                    "roughness",
                    "uroughness",
                    "vroughness",
                    "remaproughness",
                ]
            }
            "coateddiffuse" => vec![
                "reflectance",
                "roughness",
                "uroughness",
                "vroughness",
                "remaproughness",
                "thickness",
                "eta",
                "albedo",
                "g",
                "maxdepth",
                "nsamples",
                "seed",
            ],
            "mix" => vec!["materials", "amount"],
            _ => vec![],
        };
        known.extend(["type", "displacement", "normalmap"]);
        p.check_known(&known)?;
        p.string("type")?;
        for n in ["displacement", "normalmap"] {
            if let Some(param) = p.get(n) {
                return Err(param
                    .decl
                    .problem(format!("`{n}` is not supported yet on pbrt materials")));
            }
        }
        if ty == "interface" {
            p.finish()?;
            return Ok(Current::Interface);
        }
        let mut b = Builder {
            reader: self,
            p,
            at,
            textured: false,
        };
        let (m, textured) = b.build(ty)?;
        p.finish()?;
        Ok(Current::Index(self.materials.push(m, textured)))
    }
}

/// pbrt's default material: a diffuse of reflectance 0.5 on both sides.
fn default_diffuse() -> Material {
    let site = Site {
        file: 0,
        offset: 0,
        field: "default material".into(),
    };
    let inner = Properties::new(
        Format::Mitsuba,
        Kind::Bsdf,
        "diffuse",
        "pbrt's default material".into(),
        site.clone(),
    );
    let diffuse = bsdf::material(&inner, Vec::new()).expect("the default diffuse is valid");
    two_sided(diffuse, &site).expect("a diffuse can be two-sided")
}

/// `m` on both sides of the surface (as every pbrt reflecting material is).
fn two_sided(m: Material, site: &Site) -> Read<Material> {
    let p = Properties::new(
        Format::Mitsuba,
        Kind::Bsdf,
        "twosided",
        "a two-sided pbrt material".into(),
        site.clone(),
    );
    bsdf::material(
        &p,
        vec![Nested {
            value: m,
            site: site.clone(),
            label: "this material".into(),
        }],
    )
}

/// One material being built: the pbrt parameters it reads and the properties it writes.
struct Builder<'r, 'p> {
    reader: &'r mut Reader,
    p: &'p Params,
    at: &'p Site,
    textured: bool,
}

impl Builder<'_, '_> {
    /// The properties of a Mitsuba BSDF of type `ty`, named after the pbrt material.
    fn props(&self, ty: &str, pbrt: &str) -> Properties {
        Properties::new(
            Format::Mitsuba,
            Kind::Bsdf,
            ty,
            format!("{} (pbrt's \"{pbrt}\" as caustic's \"{ty}\")", self.p.owner),
            self.at.clone(),
        )
    }

    /// Adds `value` as the property `name`, given at `at`.
    fn put(&self, props: &mut Properties, name: &str, value: Value, at: &Site) {
        let found = match &value {
            Value::Number(v) => format!("the number {v}"),
            Value::Rgb(..) => "a colour".into(),
            Value::Texture(_) => "a texture".into(),
            Value::Str(s) => format!("the string \"{s}\""),
            _ => "a value".into(),
        };
        props.push(Property::new(
            name,
            value,
            found,
            [at.clone(), at.clone(), at.clone()],
        ));
    }

    /// A colour (reflectance) parameter, if given, as a property value.
    fn color(&mut self, name: &str, usage: SpectrumUse) -> Read<Option<(Value, Site)>> {
        let Some((c, at)) = self.p.color(name)? else {
            return Ok(None);
        };
        let v = self.reader.tex_value(&c, &at, false, usage)?;
        self.textured |= matches!(v, TexValue::Texture(_));
        Ok(Some((v.value(), at)))
    }

    /// A float parameter (a number or a float texture), if given.
    fn scalar(&mut self, name: &str) -> Read<Option<(TexValue, Site)>> {
        let Some((c, at)) = self.p.color(name)? else {
            return Ok(None);
        };
        let v = self
            .reader
            .tex_value(&c, &at, true, SpectrumUse::Unbounded)?;
        self.textured |= matches!(v, TexValue::Texture(_));
        Ok(Some((v, at)))
    }

    /// The microfacet α along u and v (with where roughness is given), or `None` for a
    /// smooth surface: pbrt's `roughness`, `uroughness`, `vroughness`, remapped unless
    /// `remaproughness` is false; pbrt treats α < 10⁻³ as smooth.
    fn alphas(&mut self) -> Read<Option<(Value, Value, Site)>> {
        let remap = self.p.boolean("remaproughness")?.is_none_or(|b| b.0);
        let rough = self.scalar("roughness")?;
        let u = self.scalar("uroughness")?;
        let v = self.scalar("vroughness")?;
        let zero = || (TexValue::Constant(crate::color::Rgb::ZERO), self.at.clone());
        let base = rough.unwrap_or_else(zero);
        let (u, v) = (u.unwrap_or_else(|| base.clone()), v.unwrap_or(base));
        let alpha = |(t, at): (TexValue, Site)| -> Read<(Option<f32>, Value, Site)> {
            match t {
                TexValue::Constant(c) => {
                    let r = c.x;
                    if r < 0.0 {
                        return Err(at.problem(format!("a roughness is at least 0, found {r}")));
                    }
                    let a = if remap { r.sqrt() } else { r };
                    Ok((Some(a), Value::Number(a), at))
                }
                TexValue::Texture(_) if remap => Err(at.problem(
                    "a roughness texture is read as α directly: give `\"bool remaproughness\" \
                     false` (caustic cannot take the square root of a texture)",
                )),
                t @ TexValue::Texture(_) => Ok((None, t.value(), at)),
            }
        };
        let (au, vu, at) = alpha(u)?;
        let (av, vv, _) = alpha(v)?;
        if au.is_some_and(|a| a < 1e-3) && av.is_some_and(|a| a < 1e-3) {
            return Ok(None);
        }
        Ok(Some((vu, vv, at)))
    }

    /// Puts the α of `alphas` as `alpha` (isotropic) or `alpha_u`, `alpha_v`, with GGX.
    fn put_alphas(
        &self,
        props: &mut Properties,
        (u, v, at): (Value, Value, Site),
        isotropic_only: bool,
    ) -> Read<()> {
        let same = match (&u, &v) {
            (Value::Number(a), Value::Number(b)) => a == b,
            _ => false,
        };
        self.put(props, "distribution", Value::Str("ggx".into()), &at);
        if same {
            self.put(props, "alpha", u, &at);
        } else if isotropic_only {
            return Err(at.problem(
                "an anisotropic roughness is not supported here: caustic's rough plastic is \
                 isotropic",
            ));
        } else {
            self.put(props, "alpha_u", u, &at);
            self.put(props, "alpha_v", v, &at);
        }
        Ok(())
    }

    /// Builds the caustic material for pbrt type `ty`, with whether it reads a texture.
    fn build(&mut self, ty: &str) -> Read<(Material, bool)> {
        let m = match ty {
            "diffuse" => {
                let mut props = self.props("diffuse", ty);
                if let Some((v, at)) = self.color("reflectance", SpectrumUse::Reflectance)? {
                    self.put(&mut props, "reflectance", v, &at);
                }
                let m = self.finish(&props, Vec::new())?;
                two_sided(m, self.at)?
            }
            "conductor" => self.conductor()?,
            "dielectric" | "thindielectric" => self.dielectric(ty)?,
            "coateddiffuse" => self.coated_diffuse()?,
            _ => self.mix()?,
        };
        Ok((m, self.textured))
    }

    /// The material `props` describe, its warnings recorded.
    fn finish(&mut self, props: &Properties, nested: Vec<Nested<Material>>) -> Read<Material> {
        let m = bsdf::material(props, nested)?;
        for (site, w) in props.take_warnings() {
            self.reader.warn(&site, w);
        }
        Ok(m)
    }

    fn conductor(&mut self) -> Read<Material> {
        let alphas = self.alphas()?;
        let ty = rough_or_smooth(&alphas, "roughconductor", "conductor");
        let mut props = self.props(ty, "conductor");
        if let Some((c, at)) = self.p.color("reflectance")? {
            if self.p.has("eta") || self.p.has("k") {
                return Err(
                    at.problem("give a conductor's `reflectance` or its `eta` and `k`, not both")
                );
            }
            // pbrt-v4's conductor of a given reflectance r: η = 1, k = 2√r / √(1 − r).
            let r = match self
                .reader
                .tex_value(&c, &at, false, SpectrumUse::Reflectance)?
            {
                TexValue::Constant(r) => r,
                TexValue::Texture(_) => {
                    return Err(at.problem(
                        "a textured conductor `reflectance` is not supported: caustic's \
                         conductor takes η and k",
                    ));
                }
            };
            if r.min_element() < 0.0 || r.max_element() >= 1.0 {
                return Err(
                    at.problem("a conductor's `reflectance` lies in [0, 1) in every channel")
                );
            }
            let k = r.to_array().map(|r| 2.0 * r.sqrt() / (1.0 - r).sqrt());
            self.put(
                &mut props,
                "eta",
                Value::Rgb(crate::color::Rgb::ONE, None),
                &at,
            );
            self.put(
                &mut props,
                "k",
                Value::Rgb(crate::color::Rgb::from_array(k), None),
                &at,
            );
        } else {
            for (part, default) in [("eta", "metal-Cu-eta"), ("k", "metal-Cu-k")] {
                let (c, at) = match self.p.color(part)? {
                    Some(g) => g,
                    None => (ColorParam::Named(default.into()), self.p.missing(part)),
                };
                let v = match &c {
                    ColorParam::Named(n) if n.starts_with("metal-") => {
                        Value::Rgb(spectra::metal(n, part, &at)?, None)
                    }
                    _ => {
                        let v = self
                            .reader
                            .tex_value(&c, &at, false, SpectrumUse::Unbounded)?;
                        self.textured |= matches!(v, TexValue::Texture(_));
                        v.value()
                    }
                };
                self.put(&mut props, part, v, &at);
            }
        }
        if let Some(a) = alphas {
            self.put_alphas(&mut props, a, false)?;
        }
        let m = self.finish(&props, Vec::new())?;
        two_sided(m, self.at)
    }

    /// The `eta` of a dielectric or coating (default 1.5), one number.
    fn eta(&mut self) -> Read<(f32, Site)> {
        let Some((c, at)) = self.p.color("eta")? else {
            return Ok((1.5, self.p.missing("eta")));
        };
        let sources = &self.reader.sources;
        let (eta, warning) = spectra::index(&c, &at, |f| sources.spectrum_file(f, &at))?;
        if let Some(w) = warning {
            self.reader.warn(&at, w);
        }
        Ok((eta, at))
    }

    fn dielectric(&mut self, pbrt: &str) -> Read<Material> {
        let (eta, eta_at) = self.eta()?;
        let alphas = self.alphas()?;
        let ty = match (pbrt, &alphas) {
            ("thindielectric", _) => "thindielectric",
            (_, Some(_)) => "roughdielectric",
            _ => "dielectric",
        };
        let mut props = self.props(ty, pbrt);
        self.put(&mut props, "int_ior", Value::Number(eta), &eta_at);
        self.put(&mut props, "ext_ior", Value::Number(1.0), &eta_at);
        if let Some(a) = alphas {
            if pbrt == "thindielectric" {
                return Err(a
                    .2
                    .problem("a thin dielectric is smooth in pbrt-v4: it takes no roughness"));
            }
            self.put_alphas(&mut props, a, false)?;
        }
        if eta == 1.0 && ty == "roughdielectric" {
            return Err(eta_at.problem("a rough dielectric of `eta` 1 is no surface: pbrt-v4 passes straight through it, caustic needs the indices to differ"));
        }
        self.finish(&props, Vec::new())
    }

    fn coated_diffuse(&mut self) -> Read<Material> {
        let (eta, eta_at) = self.eta()?;
        let alphas = self.alphas()?;
        let ty = rough_or_smooth(&alphas, "roughplastic", "plastic");
        let mut props = self.props(ty, "coateddiffuse");
        if let Some((v, at)) = self.color("reflectance", SpectrumUse::Reflectance)? {
            self.put(&mut props, "diffuse_reflectance", v, &at);
        }
        self.put(&mut props, "int_ior", Value::Number(eta), &eta_at);
        self.put(&mut props, "ext_ior", Value::Number(1.0), &eta_at);
        if let Some(a) = alphas {
            if !matches!(a.0, Value::Number(_)) {
                return Err(a
                    .2
                    .problem("caustic's rough plastic takes a constant roughness"));
            }
            self.put_alphas(&mut props, a, true)?;
        }
        for n in ["thickness", "albedo", "g", "maxdepth", "nsamples", "seed"] {
            self.p.get(n);
        }
        self.reader.warn(
            self.at,
            format!(
                "pbrt's \"coateddiffuse\" (a stochastically evaluated layer) is approximated by \
                 caustic's \"{ty}\" (Mitsuba's analytic coated diffuse); its `thickness`, \
                 `albedo` and `g` are not modelled"
            ),
        );
        let m = self.finish(&props, Vec::new())?;
        two_sided(m, self.at)
    }

    fn mix(&mut self) -> Read<Material> {
        let Some((names, names_at)) = self.p.strings("materials")? else {
            return Err(self
                .p
                .missing("materials")
                .problem("a \"mix\" needs its two \"string materials\""));
        };
        if names.len() != 2 {
            return Err(names_at.problem(format!(
                "a \"mix\" blends two materials, found {}",
                names.len()
            )));
        }
        let mut nested = Vec::new();
        for n in &names {
            match self.reader.materials.named(n, &names_at)? {
                Current::Index(i) => {
                    self.textured |= self.reader.materials.is_textured(i);
                    nested.push(Nested {
                        value: self.reader.materials.materials[i].clone(),
                        site: names_at.clone(),
                        label: format!("material \"{n}\""),
                    });
                }
                Current::Interface => {
                    return Err(names_at.problem(format!(
                        "the material \"{n}\" is an \"interface\", which cannot be mixed"
                    )));
                }
            }
        }
        let mut props = self.props("blendbsdf", "mix");
        let (amount, at) = self.scalar("amount")?.unwrap_or((
            TexValue::Constant(crate::color::Rgb::splat(0.5)),
            self.p.missing("amount"),
        ));
        let weight = match amount {
            TexValue::Constant(c) => Value::Number(c.x),
            t => t.value(),
        };
        // pbrt picks the second material with probability `amount`: Mitsuba's `weight`.
        self.put(&mut props, "weight", weight, &at);
        self.finish(&props, nested)
    }
}

/// Mitsuba's plugin `rough` where pbrt's roughness gives microfacet α ([`alphas`]), its smooth
/// counterpart `smooth` where the surface is smooth.
///
/// [`alphas`]: Builder::alphas
fn rough_or_smooth<T>(
    alphas: &Option<T>,
    rough: &'static str,
    smooth: &'static str,
) -> &'static str {
    if alphas.is_some() { rough } else { smooth }
}
