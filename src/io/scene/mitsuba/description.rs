//! A Mitsuba element's properties as a plugin description ([`crate::plugin::Properties`]),
//! for the constructors the TOML reader calls too: every plugin reader (`bsdf.rs`,
//! `emitter.rs`, `shape.rs`...) reads its element through [`Reader::description_as`], hands
//! the description to its plugin's constructor and reports what that approximated
//! ([`Reader::take_warnings`]).

use super::document::Problem;
use super::reader::Reader;
use super::xml::{El, Loc, Props, Read, Val};
use crate::plugin::{self, Format, Kind, Properties, Property, Site, Value};

impl From<Loc> for Site {
    fn from(loc: Loc) -> Self {
        Site {
            file: loc.file,
            offset: loc.offset,
            field: loc.field,
        }
    }
}

impl From<Site> for Loc {
    fn from(site: Site) -> Self {
        Loc {
            file: site.file,
            offset: site.offset,
            field: site.field,
        }
    }
}

impl From<plugin::Problem> for Problem {
    fn from(p: plugin::Problem) -> Self {
        Loc::from(p.site).problem(p.message)
    }
}

impl Reader {
    /// The plugin description of a `kind` object of plugin kind `plugin` (a BSDF, a medium, a
    /// light, a shape...): its properties as typed values, each texture read. A `bumpmap`
    /// takes its height field as a `<texture>` of any name or nested in it: that texture is
    /// its `height`.
    pub(super) fn description_as(
        &mut self,
        plugin: Kind,
        kind: &str,
        props: &Props,
    ) -> Read<Properties> {
        let owner = props.owner;
        let (describe, site) = (owner.describe(), owner.loc().into());
        let mut d = Properties::new(Format::Mitsuba, plugin, kind, describe, site);
        if kind == "bumpmap" {
            let mut heights: Vec<(El, Loc)> = props.textures_of_any_name();
            let nested = props.nested.iter().filter(|n| n.obj.tag() == "texture");
            heights.extend(nested.map(|n| (n.obj, n.site.loc())));
            if let Some((_, second)) = heights.get(1) {
                return Err(second.problem(
                    "a \"bumpmap\" takes one <texture> (its height field); this is a second",
                ));
            }
            if let Some((texture, at)) = heights.pop() {
                let at = Site::from(at);
                d.push(Property::new(
                    "height",
                    Value::Texture(self.texture(texture)?),
                    "<texture>".to_string(),
                    [at.clone(), at.clone(), at],
                ));
            }
        }
        for p in props.all() {
            if kind == "bumpmap" && p.texture.is_some() {
                continue;
            }
            let value = match (&p.val, p.texture) {
                (_, Some(texture)) => Value::Texture(self.texture(texture)?),
                (Val::Float(v), _) => Value::Number(*v),
                (Val::Integer(i), _) => Value::Number(*i as f32),
                (Val::Boolean(b), _) => Value::Bool(*b),
                (Val::Str(s), _) => Value::Str(s.clone()),
                (Val::Rgb(c), _) => Value::Rgb(*c, None),
                (Val::Spectrum(s), _) => Value::Spectrum(s.clone()),
                (Val::Point(v) | Val::Vector(v), _) => Value::Vector(*v),
                (Val::Transform(m), _) => Value::Transform(*m),
                _ => Value::Other,
            };
            let at = |loc: Loc| Site::from(loc);
            d.push(Property::new(
                p.name,
                value,
                p.val.kind().to_string(),
                [at(p.el.loc()), at(p.el.loc()), at(p.loc())],
            ));
        }
        Ok(d)
    }

    /// Reports, as warnings, what the constructor that read `description` approximated.
    pub(super) fn take_warnings(&mut self, description: &Properties) {
        for (site, message) in description.take_warnings() {
            self.warn(&site.into(), message);
        }
    }
}
