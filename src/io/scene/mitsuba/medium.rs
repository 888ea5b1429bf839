//! `<medium>` and `<phase>`: Mitsuba's participating media, read by the medium's own
//! constructor ([`crate::plugin::medium::medium`], the one the TOML reader calls too), and
//! where they are: a shape's `interior` and `exterior` (a nested `<medium name="interior">` or
//! a `<ref name="interior" id="..."/>`), the sensor's `exterior`.

use super::reader::Reader;
use super::xml::{El, Props, Read};
use super::{plugin_type, resolve_file};
use crate::color::Rgb;
use crate::medium::Volume;
use crate::medium::grid::{GridVolume, read_vol};
use crate::plugin::{self, Kind};
use crate::spectrum::SpectrumUse;

/// Mitsuba's other medium types, and why they are refused.
const UNSUPPORTED_MEDIA: &[(&str, &str)] = &[];

/// Mitsuba's volume types that caustic reads.
const VOLUMES: &[&str] = &["gridvolume", "constvolume"];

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
        let mut volumes = Vec::new();
        for n in props.nested.iter().filter(|n| n.obj.tag() == "volume") {
            let Some(name) = n.site.attr("name") else {
                return Err(n.site.problem(
                    "a <volume> in a medium needs a `name`: the parameter it gives (`sigma_t`, \
                     `albedo`)",
                ));
            };
            if kind == "homogeneous" {
                return Err(n.site.problem(
                    "a homogeneous medium takes constant coefficients in caustic (no textured \
                     albedo yet): use a \"heterogeneous\" medium for a <volume>",
                ));
            }
            let volume = self.volume(n.obj)?;
            let at: crate::plugin::Site = n.site.loc().into();
            volumes.push(crate::plugin::Property::new(
                name.value.clone(),
                crate::plugin::Value::Volume(std::sync::Arc::new(volume)),
                "a <volume>".to_string(),
                [at.clone(), at.clone(), at],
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
        let mut description = self.description_as(Kind::Medium, kind, &props)?;
        for v in volumes {
            if let Some(first) = description.get(&v.name) {
                let message = format!(
                    "`{}` is given twice in the medium (first as {})",
                    v.name, first.at.field
                );
                return Err(
                    crate::io::scene::mitsuba::xml::Loc::from(v.at.clone()).problem(message)
                );
            }
            description.push(v);
        }
        let medium = plugin::medium::medium(&description, phase)?;
        props.finish()?;
        let index = self.media.len() as u32;
        self.media.push(medium);
        self.medium_of.insert(el.id(), index);
        Ok(index)
    }

    /// The volume of a `<volume>` element: a `gridvolume` (its `.vol` file read and checked)
    /// or a `constvolume`.
    fn volume(&mut self, el: El) -> Read<Volume> {
        let kind = plugin_type(&el, "volume", VOLUMES, &[])?;
        let props = Props::read(el, &[])?;
        let volume = if kind == "constvolume" {
            let value = match props.color_as("value", SpectrumUse::Unbounded)? {
                None => Rgb::ONE,
                Some((c, loc)) => {
                    if !(c.is_finite() && c.min_element() >= 0.0) {
                        return Err(loc.problem(format!(
                            "a volume's `value` must be finite and at least 0, found {c}"
                        )));
                    }
                    c
                }
            };
            Volume::Constant(value)
        } else {
            let (name, loc) = props.string("filename")?.ok_or_else(|| {
                props
                    .missing("string", "filename")
                    .problem("a \"gridvolume\" needs a `filename` (a Mitsuba .vol file)")
            })?;
            let path = resolve_file(&el, name, &loc)?;
            let bytes = std::fs::read(&path)
                .map_err(|e| loc.problem(format!("cannot read {}: {e}", path.display())))?;
            let file =
                read_vol(&bytes).map_err(|e| loc.problem(format!("{}: {e}", path.display())))?;
            for (param, allowed) in [("filter_type", "trilinear"), ("wrap_mode", "clamp")] {
                if let Some((value, at)) = props.string(param)?
                    && value != allowed
                {
                    return Err(at.problem(format!(
                        "`{param}` \"{value}\" is not supported: caustic's grids are read with \
                         Mitsuba's default, \"{allowed}\""
                    )));
                }
            }
            let use_grid_bbox = props.boolean("use_grid_bbox")?.is_some_and(|(b, _)| b);
            let (to_world, t_loc) = match props.transform("to_world")? {
                Some((m, l)) => (m, l),
                None => (
                    glam::Affine3A::IDENTITY,
                    props.missing("transform", "to_world"),
                ),
            };
            let grid = GridVolume::new(file, to_world, use_grid_bbox)
                .ok_or_else(|| t_loc.problem("makes the grid degenerate: not invertible"))?;
            Volume::Grid(std::sync::Arc::new(grid))
        };
        props.finish()?;
        Ok(volume)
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
