//! `<shape>`: Mitsuba's shapes as caustic's objects, with their BSDF, media and area emitter.
//! Each shape's geometry becomes a plugin description that the shape's own constructor reads
//! ([`crate::plugin::shape::shape`], the one the TOML reader calls too); the reader here
//! reads what is Mitsuba's syntax: the nested `<bsdf>`, `<medium>` and `<emitter>`, and the
//! `shapegroup`s and `instance`s that share shapes.

use super::reader::{Group, Reader};
use super::xml::{El, Nested, Props, Read};
use super::{at_most_one, plugin_type};
use crate::geometry::Transform;
use crate::geometry::shape::{Instance, Shape};
use crate::light::{AreaLight, Light};
use crate::plugin::{self, Format, Kind};
use crate::scene::Object;
use glam::Affine3A;
use std::sync::Arc;

/// Mitsuba's shape types that caustic reads: the plugins' and the two that share shapes.
fn shape_types() -> Vec<&'static str> {
    plugin::shape::types(Format::Mitsuba)
        .chain(["shapegroup", "instance"])
        .collect()
}

/// Mitsuba's other shape types, and why they are refused.
const UNSUPPORTED: &[(&str, &str)] = &[
    ("bsplinecurve", "caustic has no curves"),
    ("linearcurve", "caustic has no curves"),
    ("sdfgrid", "caustic has no implicit surfaces"),
    ("ellipsoids", "caustic has no ellipsoids"),
    ("ellipsoidsmesh", "caustic has no ellipsoids"),
    ("merge", "give the shapes one by one"),
];

impl Reader {
    /// A `<shape>` of the scene: its object (with its BSDF and, when it has one, its area
    /// emitter), a `shapegroup`'s definition, or an `instance`'s objects.
    pub(super) fn shape(&mut self, el: El) -> Read<()> {
        let kind = plugin_type(&el, "shape", &shape_types(), UNSUPPORTED)?;
        match kind {
            "shapegroup" => {
                self.shapegroup(el)?;
            }
            "instance" => self.instance(el)?,
            _ => {
                let object = self.shape_object(el, kind, false)?;
                if let Some(radiance) = &object.emission {
                    self.lights.push(Light::Area(AreaLight {
                        object: self.objects.len(),
                        radiance: radiance.clone(),
                    }));
                }
                self.objects.push(object);
            }
        }
        Ok(())
    }

    /// The shapes of a `<shape type="shapegroup">`, read once however many instances use it.
    /// As in Mitsuba, a group holds plain shapes: no emitters, groups or instances.
    fn shapegroup(&mut self, el: El) -> Read<Group> {
        if let Some(group) = self.groups.get(&el.id()) {
            return Ok(Arc::clone(group));
        }
        let props = Props::read(el, &["shape"])?;
        props.finish()?;
        let mut members = Vec::new();
        for n in &props.nested {
            if n.site.tag() == "ref" {
                return Err(n
                    .site
                    .problem("a shapegroup holds its shapes themselves: nest each <shape> in it"));
            }
            let kind = plugin_type(&n.obj, "shape", &shape_types(), UNSUPPORTED)?;
            if kind == "shapegroup" || kind == "instance" {
                return Err(n.obj.problem(format!(
                    "a shapegroup cannot hold a \"{kind}\" (Mitsuba has no nested instancing)"
                )));
            }
            let object = self.shape_object(n.obj, kind, true)?;
            members.push((Arc::new(object.shape), object.material));
        }
        if members.is_empty() {
            return Err(el.problem("the shapegroup holds no shapes"));
        }
        let group: Group = Arc::new(members);
        self.groups.insert(el.id(), Arc::clone(&group));
        Ok(group)
    }

    /// `<shape type="instance">`: the shapes of the shapegroup it refers to, placed by its
    /// `to_world`, sharing the group's geometry.
    fn instance(&mut self, el: El) -> Read<()> {
        let props = Props::read(el, &["shape"])?;
        let (to_world, loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        let group = match props.nested.as_slice() {
            [one] => {
                let kind = plugin_type(&one.obj, "shape", &shape_types(), UNSUPPORTED)?;
                if kind != "shapegroup" {
                    return Err(one.site.problem(format!(
                        "an instance places a shapegroup, not a \"{kind}\" shape"
                    )));
                }
                self.shapegroup(one.obj)?
            }
            [] => {
                return Err(el.problem(
                    "an instance needs the shapegroup it places: <ref id=\"...\"/> to a \
                     <shape type=\"shapegroup\" id=\"...\">",
                ));
            }
            [_, second, ..] => {
                return Err(second.site.problem("an instance places one shapegroup"));
            }
        };
        props.finish()?;
        let transform = Transform::from_affine(to_world).ok_or_else(|| {
            loc.problem("makes the instance degenerate: the transform is not invertible")
        })?;
        for (shape, material) in group.iter() {
            let Some(instance) = Instance::new(Arc::clone(shape), transform) else {
                return Err(el.problem("an instance of an unbounded shape"));
            };
            self.objects
                .push(Object::new(Shape::Instance(instance), *material));
        }
        Ok(())
    }

    /// The object of a shape of type `kind` (not a group or an instance), with its material
    /// and area emission; `in_group` for a member of a shapegroup, which may not emit.
    fn shape_object(&mut self, el: El, kind: &str, in_group: bool) -> Read<Object> {
        let props = Props::read(el, &["bsdf", "emitter", "medium"])?;
        let bsdf = at_most_one(&props, "bsdf", "a shape has one BSDF")?;
        if in_group && let Some(m) = props.nested.iter().find(|n| n.obj.tag() == "medium") {
            return Err(m
                .site
                .problem("a shape in a shapegroup cannot bound a medium: give the shape itself"));
        }
        let media = self.media_of(&props, &["interior", "exterior"])?;
        let emitter = at_most_one(&props, "emitter", "a shape has one area emitter")?;
        let description = self.description_as(Kind::Shape, kind, &props)?;
        let shape = plugin::shape::shape(&description, &|name| el.resolve(name))?.shape;
        let material = match bsdf {
            Some(n) => self.bsdf(n.obj)?,
            // Mitsuba 3 gives an emitting shape without a BSDF a black one (it emits and does
            // not reflect); 0.6 gave every shape the grey default.
            None if emitter.is_some() && !el.is_legacy() => self.black_material(),
            None => self.default_material(),
        };
        self.bind_attributes(material, &shape, kind, &el)?;
        let mut object = Object::new(shape, material);
        for (side, index) in media {
            if side == "interior" {
                object.media.interior = Some(index);
            } else {
                object.media.exterior = Some(index);
            }
        }
        if let (Some(e), true) = (emitter, in_group) {
            return Err(e.site.problem(
                "a shape in a shapegroup cannot emit: Mitsuba does not instance emitters",
            ));
        }
        if let Some(e) = emitter {
            self.attach_emitter(&mut object, e, kind)?;
        }
        Ok(object)
    }

    /// Gives `object` (a shape of type `kind`) the radiance of its area emitter `e`.
    /// Mitsuba's Cornell boxes define the light's emitter at the top level and refer to it from
    /// the luminaire; an area emitter belongs to one shape, so a second shape naming it (nested
    /// in one, referred to by another, or referred to twice) is an error, as in Mitsuba.
    fn attach_emitter(&mut self, object: &mut Object, e: Nested, kind: &str) -> Read<()> {
        if let Some(first) = self.area_users.get(&e.obj.id()) {
            return Err(e.site.problem(format!(
                "this area emitter already belongs to the shape at {}: an area emitter \
                 lights one shape, so nest one <emitter type=\"area\"> in each shape that \
                 emits",
                e.site.doc.place(first.file, first.offset, e.site.file())
            )));
        }
        self.area_users.insert(e.obj.id(), e.site.loc());
        let radiance = self.area_emitter(e.obj)?;
        if object.shape.area().is_none() {
            return Err(e
                .obj
                .problem(format!("caustic cannot sample a {kind} as an area light")));
        }
        object.emission = Some(radiance);
        Ok(())
    }
}
