//! The medium and phase-function plugins by name: each type's parameter table (in its file of
//! `src/medium/`) and the constructors both scene formats call.

use super::{Format, Nested, Properties, Read, Value};
use crate::color::Rgb;
use crate::medium::{
    HenyeyGreenstein, Heterogeneous, Homogeneous, Medium, PhaseFunction, Volume, henyey_greenstein,
};
use crate::spectrum::SpectrumUse;

/// The medium types, each with its parameter table ([`super::parameters`]).
pub const TYPES: &[(&str, &str)] = &[
    ("homogeneous", crate::medium::homogeneous::PARAMETERS),
    ("heterogeneous", crate::medium::heterogeneous::PARAMETERS),
];

/// The phase-function types, each with its parameter table.
pub const PHASE_TYPES: &[(&str, &str)] = &[
    ("isotropic", NO_PARAMETERS),
    ("hg", henyey_greenstein::PARAMETERS),
];

/// The table of a plugin without parameters.
const NO_PARAMETERS: &str = "| parameter | takes | default | meaning |\n|---|---|---|---|\n";

/// The names of the medium types.
pub fn types() -> impl Iterator<Item = &'static str> {
    TYPES.iter().map(|&(n, _)| n)
}

/// The names of the phase-function types.
pub fn phase_types() -> impl Iterator<Item = &'static str> {
    PHASE_TYPES.iter().map(|&(n, _)| n)
}

/// The phase function a `<phase>` description gives.
///
/// # Panics
/// If its type is not one of [`PHASE_TYPES`]: the front-end checks that first.
pub fn phase(p: &Properties) -> Read<PhaseFunction> {
    let table = table_of(PHASE_TYPES, &p.type_name);
    p.check_known(table)?;
    let phase = phase_of(p, &p.type_name.clone(), "g")?;
    p.finish()?;
    Ok(phase)
}

/// The phase function of type `kind` with its asymmetry read from `g_name`.
fn phase_of(p: &Properties, kind: &str, g_name: &str) -> Read<PhaseFunction> {
    Ok(match kind {
        "hg" => {
            let (g, _) = p.number_in(
                g_name,
                HenyeyGreenstein::DEFAULT_G,
                |g| g > -1.0 && g < 1.0,
                "in (-1, 1)",
            )?;
            PhaseFunction::HenyeyGreenstein(HenyeyGreenstein::new(g))
        }
        _ => PhaseFunction::Isotropic,
    })
}

/// The medium a description gives, with the phase function nested in it (Mitsuba's
/// `<phase>`; TOML names it in `phase`): its parameters are checked against its type's
/// table, read, and any left unread is an error.
///
/// # Panics
/// If its type is not one of [`TYPES`]: the front-end checks that first.
pub fn medium(p: &Properties, nested: Option<Nested<PhaseFunction>>) -> Read<Medium> {
    let table = table_of(TYPES, &p.type_name);
    p.check_known(table)?;
    let phase = match (p.format, nested) {
        (_, Some(n)) => n.value,
        (Format::Toml, None) => {
            let kind = match p.string("phase")? {
                None => "isotropic".to_string(),
                Some((name, at)) => {
                    if !PHASE_TYPES.iter().any(|(n, _)| *n == name) {
                        return Err(at.problem(format!(
                            "unknown phase function {name:?}; the phase functions are {}",
                            super::quoted(phase_types())
                        )));
                    }
                    name.to_string()
                }
            };
            if kind != "hg"
                && let Some(g) = p.get("g")
            {
                return Err(g.key.problem(
                    "`g` is the asymmetry of the \"hg\" phase function: set `phase = \"hg\"`",
                ));
            }
            phase_of(p, &kind, "g")?
        }
        (Format::Mitsuba, None) => PhaseFunction::Isotropic,
    };
    let medium = match p.type_name.as_str() {
        "heterogeneous" => Medium::Heterogeneous(Box::new(heterogeneous(p, phase)?)),
        _ => Medium::Homogeneous(homogeneous(p, phase)?),
    };
    p.finish()?;
    Ok(medium)
}

/// `homogeneous`: `sigma_t` and `albedo`, or `sigma_s` and `sigma_a`, times `scale`.
fn homogeneous(p: &Properties, phase: PhaseFunction) -> Read<Homogeneous> {
    let coefficient = |name: &str| p.color_given(name, SpectrumUse::Unbounded);
    let constant =
        |name: &str, given: Option<(crate::texture::ColorValue, super::Site)>| match given {
            None => Ok(None),
            Some((crate::texture::Textured::Constant(c), at)) => Ok(Some((c, at))),
            Some((_, at)) => Err(at.problem(format!(
                "`{name}` of {} takes a constant (caustic has no textured media yet)",
                p.owner
            ))),
        };
    let sigma_t = constant("sigma_t", coefficient("sigma_t")?)?;
    let albedo = constant("albedo", p.color_given("albedo", SpectrumUse::Reflectance)?)?;
    let sigma_s = constant("sigma_s", coefficient("sigma_s")?)?;
    let sigma_a = constant("sigma_a", coefficient("sigma_a")?)?;
    let (scale, _) = p.number_in("scale", 1.0, |s| s.is_finite() && s >= 0.0, "at least 0")?;
    let (sigma_t, albedo) = match (sigma_s, sigma_a) {
        (None, None) => (
            sigma_t.map_or(Rgb::ONE, |(c, _)| c),
            albedo.map_or(Rgb::splat(0.75), |(c, _)| c),
        ),
        (s, a) => {
            if let Some((_, at)) = sigma_t.as_ref().or(albedo.as_ref()) {
                return Err(at.problem(
                    "give `sigma_t` and `albedo`, or `sigma_s` and `sigma_a`, not both pairs",
                ));
            }
            let s = s.map_or(Rgb::ZERO, |(c, _)| c);
            let a = a.map_or(Rgb::ZERO, |(c, _)| c);
            let t = s + a;
            let albedo = Rgb::select(t.cmpgt(Rgb::ZERO), s / t, Rgb::ZERO);
            (t, albedo)
        }
    };
    let sigma_t = sigma_t * scale;
    if !sigma_t.is_finite() {
        return Err(p.site.problem(format!(
            "the extinction of {} (times `scale`) is not finite",
            p.owner
        )));
    }
    let mut m = Homogeneous::new(sigma_t, albedo, phase);
    m.sample_emitters = p.boolean("sample_emitters", true)?;
    Ok(m)
}

/// `heterogeneous`: `sigma_t` and `albedo`, each a volume or a constant, and `scale`.
fn heterogeneous(p: &Properties, phase: PhaseFunction) -> Read<Heterogeneous> {
    let sigma_t = volume_or_colour(p, "sigma_t", 1.0, SpectrumUse::Unbounded)?;
    let albedo = volume_or_colour(p, "albedo", 0.75, SpectrumUse::Reflectance)?;
    if let (Volume::Grid(g), Some(at)) = (&albedo, p.get("albedo").map(|q| q.at.clone()))
        && g.max().max_element() > 1.0
    {
        return Err(at.problem(format!(
            "the albedo grid of {} reaches {}: an albedo lies in [0, 1]",
            p.owner,
            g.max().max_element()
        )));
    }
    let (scale, _) = p.number_in("scale", 1.0, |s| s.is_finite() && s >= 0.0, "at least 0")?;
    let mut m = Heterogeneous::new(sigma_t, albedo, scale, phase);
    if !m.majorant().is_finite() {
        return Err(p.site.problem(format!(
            "the extinction of {} (times `scale`) is not finite",
            p.owner
        )));
    }
    m.sample_emitters = p.boolean("sample_emitters", true)?;
    Ok(m)
}

/// A coefficient given as a volume (a grid or a `constvolume`, read by the front-end) or as a
/// constant colour read as `usage`, `default` (grey) if left out.
fn volume_or_colour(p: &Properties, name: &str, default: f32, usage: SpectrumUse) -> Read<Volume> {
    if let Some(q) = p.get(name)
        && let Value::Volume(v) = &q.value
    {
        return Ok((**v).clone());
    }
    Ok(Volume::Constant(p.rgb(name, default, usage)?))
}

/// The parameter table of type `name` in `types`.
fn table_of(types: &[(&str, &'static str)], name: &str) -> &'static str {
    types
        .iter()
        .find(|(n, _)| *n == name)
        .map(|&(_, t)| t)
        .unwrap_or_else(|| panic!("{name:?} is not a type of this kind"))
}
