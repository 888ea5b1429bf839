//! `<medium>` and `<phase>`: Mitsuba's participating media, read by the medium's own
//! constructor ([`crate::plugin::medium::medium`], the one the TOML reader calls too), and
//! where they are: a shape's `interior` and `exterior` (a nested `<medium name="interior">` or
//! a `<ref name="interior" id="..."/>`), the sensor's `exterior`.

use super::xml::{El, Props, Read};
use super::{Reader, plugin_type};
use crate::plugin::{self, Kind};

/// Mitsuba's other medium types, and why they are refused.
const UNSUPPORTED_MEDIA: &[(&str, &str)] = &[(
    "heterogeneous",
    "caustic has no grid volumes yet (give a homogeneous medium)",
)];

/// Mitsuba's other phase functions, and why they are refused.
const UNSUPPORTED_PHASES: &[(&str, &str)] = &[
    ("rayleigh", "caustic has no Rayleigh phase function yet"),
    ("sggx", "caustic has no microflake phase functions"),
    ("tabphase", "caustic has no tabulated phase functions"),
    ("blendphase", "caustic has no blended phase functions"),
];

impl Reader {
    /// The index of the medium a `<medium>` element describes, read once however often it is
    /// referenced.
    pub(super) fn medium(&mut self, el: El) -> Read<u32> {
        if let Some(&index) = self.medium_of.get(&el.id()) {
            return Ok(index);
        }
        let types: Vec<&str> = plugin::medium::types().collect();
        let kind = plugin_type(&el, "medium", &types, UNSUPPORTED_MEDIA)?;
        let props = Props::read(el, &["phase", "volume"])?;
        if let Some(volume) = props.nested.iter().find(|n| n.obj.tag() == "volume") {
            return Err(volume.site.problem(
                "a <volume> is not supported: caustic's homogeneous media take constant \
                 coefficients (no grid or textured volumes yet)",
            ));
        }
        let mut phases = props.nested.iter().filter(|n| n.obj.tag() == "phase");
        let first = phases.next().copied();
        if let Some(second) = phases.next() {
            return Err(second
                .site
                .problem("a medium has one phase function; this is a second <phase>"));
        }
        let phase = match first {
            Some(n) => Some(plugin::Nested {
                value: self.phase(n.obj)?,
                site: n.site.loc().into(),
                label: "this <phase>".to_string(),
            }),
            None => None,
        };
        let description = self.description_as(Kind::Medium, kind, &props)?;
        let medium = plugin::medium::medium(&description, phase)?;
        props.finish()?;
        let index = self.media.len() as u32;
        self.media.push(medium);
        self.medium_of.insert(el.id(), index);
        Ok(index)
    }

    /// The phase function of a `<phase>` element.
    fn phase(&mut self, el: El) -> Read<crate::medium::PhaseFunction> {
        let types: Vec<&str> = plugin::medium::phase_types().collect();
        let kind = plugin_type(&el, "phase", &types, UNSUPPORTED_PHASES)?;
        let props = Props::read(el, &[])?;
        let description = self.description_as(Kind::Phase, kind, &props)?;
        let phase = plugin::medium::phase(&description)?;
        props.finish()?;
        Ok(phase)
    }

    /// The media nested in or referred to by an object (its `<medium>`s and `<ref>`s to
    /// them), by the `name` each is given: one of `names` (`interior`, `exterior`), each once.
    pub(super) fn media_of(&mut self, props: &Props, names: &[&str]) -> Read<Vec<(String, u32)>> {
        let mut out: Vec<(String, u32, El)> = Vec::new();
        for n in props.nested.iter().filter(|n| n.obj.tag() == "medium") {
            let expected = names
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(" or ");
            let Some(name) = n.site.attr("name") else {
                return Err(n.site.problem(format!(
                    "a medium in {} needs a `name`: {expected} (the side of the surface it \
                     fills)",
                    props.owner.describe()
                )));
            };
            if !names.contains(&name.value.as_str()) {
                return Err(n.site.attr_problem(
                    name,
                    format!(
                        "a medium in {} is named {expected}, found {:?}",
                        props.owner.describe(),
                        name.value
                    ),
                ));
            }
            if let Some((_, _, first)) = out.iter().find(|(m, _, _)| *m == name.value) {
                return Err(n.site.problem(format!(
                    "the {} medium is given twice (first at {})",
                    name.value,
                    n.site.place_of(first)
                )));
            }
            let index = self.medium(n.obj)?;
            out.push((name.value.clone(), index, n.site));
        }
        Ok(out.into_iter().map(|(n, i, _)| (n, i)).collect())
    }
}
