//! Mitsuba 0.5/0.6 scenes, read as Mitsuba 0.6 meant them: an upgrade pass that rewrites each
//! element of a file whose `<scene version>` is below 2.0.0 into the Mitsuba 3 vocabulary the
//! plugin readers understand, before they see it.
//!
//! Mitsuba 3 refuses most 0.x scenes (Bitterli's "Rendering Resources" among them): it turns
//! their camelCase names into snake_case (`maxDepth` → `max_depth`, done as the tree is built,
//! [`super::document`]) and stops at the first plugin or parameter it no longer has. This pass
//! goes on from there, element by element, in the tree of [`Doc`]:
//!
//! - **values** ([`values`]): `<srgb>`, `<rgb value="#rrggbb">`, a `<spectrum>` of one or three
//!   numbers (Mitsuba 0.6's RGB build keeps them as they are) and `<blackbody>` become `<rgb>`;
//! - **plugins** ([`plugins`]): each 0.x plugin becomes the Mitsuba 3 plugin caustic reads for
//!   it (`ldrfilm` → `hdrfilm`, `sobol` → `independent`, `roughdiffuse` → `diffuse`, `coating`
//!   over a diffuse base → `plastic`, …) and its 0.x-only parameters are renamed, converted
//!   (`uoffset`/`uscale` → `to_uv`, `highQualityEdges` → `sample_border`) or removed.
//!
//! The rules are the table of `docs/mitsuba.md` ("Mitsuba 0.5/0.6 scenes"). What is exact is
//! silent. Each approximation is one warning at the line of the element or parameter it is
//! about; a 0.x plugin or parameter with no counterpart that would change the image is an
//! error naming its file, line and element (exit code 2), never dropped. Parameters that only
//! choose how an algorithm samples (a photon count, a Markov chain's mutation rates) change
//! the noise and not the expected image: they are dropped with one warning per element that
//! names them.
//!
//! New elements (a `<transform name="to_uv">` made of `uoffset` and `uscale`, the two BSDFs of
//! a `phong`) are placed at the element they are made from, so that every later error or
//! warning about them points at a line the user wrote.

mod plugins;
mod values;

use super::document::{Attr, Doc, Loc, Node, NodeId, Problem, Read};
use crate::numbers::finite;
use std::collections::HashSet;

/// Upgrades every element of the scene's Mitsuba 0.x files in place and returns the warnings
/// about what it approximates (file, line and element each), in document order.
pub(super) fn upgrade(doc: &mut Doc) -> Read<Vec<(Loc, String)>> {
    if !doc.files.iter().any(|f| f.legacy) {
        return Ok(Vec::new());
    }
    let mut pass = Upgrade {
        doc,
        warnings: Vec::new(),
        visited: HashSet::new(),
    };
    let root = pass.doc.root;
    pass.visit(root, None)?;
    Ok(pass.warnings)
}

/// The state of the pass over the tree.
struct Upgrade<'d> {
    doc: &'d mut Doc,
    warnings: Vec<(Loc, String)>,
    /// Elements already upgraded (an element may be reached twice: through a `<ref>`, or as
    /// the nested BSDF a `coating` looks into before its own turn).
    visited: HashSet<NodeId>,
}

/// What becomes of an element: itself (changed or not), another element in its place, or
/// nothing (a parameter with no effect, removed).
enum Outcome {
    Keep,
    Replace(NodeId),
    Remove,
}

impl Upgrade<'_> {
    /// Upgrades `id` (whose parent is `parent`) and then its children; the element that takes
    /// its place, if any.
    fn visit(&mut self, id: NodeId, parent: Option<NodeId>) -> Read<Option<NodeId>> {
        if !self.visited.insert(id) {
            return Ok(Some(id));
        }
        let id = if self.is_legacy(id) {
            match self.element(id, parent)? {
                Outcome::Keep => id,
                Outcome::Remove => return Ok(None),
                Outcome::Replace(other) => {
                    self.visited.remove(&other);
                    return self.visit(other, parent);
                }
            }
        } else {
            id
        };
        let children = self.node(id).children.clone();
        let mut kept = Vec::with_capacity(children.len());
        for c in children {
            if let Some(k) = self.visit(c, Some(id))? {
                kept.push(k);
            }
        }
        self.doc.nodes[id as usize].children = kept;
        Ok(Some(id))
    }

    /// Upgrades one element of a 0.x file by its tag.
    fn element(&mut self, id: NodeId, parent: Option<NodeId>) -> Read<Outcome> {
        let tag = self.tag(id).to_string();
        match tag.as_str() {
            "srgb" | "rgb" | "spectrum" | "blackbody" => self.value(id, parent),
            "integrator" => self.integrator(id),
            "sensor" => self.sensor(id),
            "film" => self.film(id),
            "sampler" => self.sampler(id),
            "bsdf" => self.bsdf(id),
            "texture" => self.texture(id, parent),
            "emitter" => self.emitter(id),
            "shape" => self.shape(id),
            "medium" => self.medium(id),
            "ref" => self.medium_ref(id),
            "subsurface" => Err(self.problem(
                id,
                "a Mitsuba 0.6 <subsurface> (dipole subsurface scattering) has no counterpart \
                 in caustic, which renders no subsurface transport",
            )),
            // A rotation by 0° is the identity whatever its axis (0.6 point-cloud templates
            // write `<rotate x="0" y="0" z="0" angle="0"/>`, which has none).
            "rotate"
                if self
                    .attr(id, "angle")
                    .and_then(|a| a.trim().parse::<f64>().ok())
                    == Some(0.0) =>
            {
                Ok(Outcome::Remove)
            }
            "lookAt" => Err(self.problem(
                id,
                "<lookAt> with `ox`, `oy`, … is Mitsuba 0.3's: write <lookat origin=\"x, y, z\" \
                 target=\"x, y, z\" up=\"x, y, z\"/>, as Mitsuba 0.5 and later do",
            )),
            _ => Ok(Outcome::Keep),
        }
    }

    // ---- the tree ----

    fn node(&self, id: NodeId) -> &Node {
        &self.doc.nodes[id as usize]
    }

    fn is_legacy(&self, id: NodeId) -> bool {
        self.doc.files[self.node(id).file as usize].legacy
    }

    fn tag(&self, id: NodeId) -> &str {
        &self.node(id).tag
    }

    fn attr(&self, id: NodeId, name: &str) -> Option<&str> {
        self.node(id)
            .attrs
            .iter()
            .find(|a| a.name == name)
            .map(|a| a.value.as_str())
    }

    /// The plugin type (`""` when there is none).
    fn kind(&self, id: NodeId) -> String {
        self.attr(id, "type").unwrap_or("").to_string()
    }

    /// Sets the attribute `name` (added at the element's `<` when it is new).
    fn set_attr(&mut self, id: NodeId, name: &str, value: &str) {
        let node = &mut self.doc.nodes[id as usize];
        if let Some(a) = node.attrs.iter_mut().find(|a| a.name == name) {
            a.value = value.to_string();
        } else {
            node.attrs.push(Attr {
                name: name.to_string(),
                value: value.to_string(),
                name_at: node.at,
                value_at: node.at,
                written: None,
            });
        }
    }

    fn remove_attr(&mut self, id: NodeId, name: &str) {
        self.doc.nodes[id as usize].attrs.retain(|a| a.name != name);
    }

    /// Gives the object `id` the Mitsuba 3 plugin type `to`, remembering the one it was
    /// written with for messages.
    fn set_kind(&mut self, id: NodeId, to: &str) {
        let from = self.kind(id);
        if from != to {
            self.doc.legacy_types.entry(id).or_insert(from);
            self.set_attr(id, "type", to);
        }
    }

    /// The first child of `id` that `is` holds for.
    fn child(&self, id: NodeId, is: impl Fn(NodeId) -> bool) -> Option<NodeId> {
        self.node(id).children.iter().copied().find(|&c| is(c))
    }

    /// The child whose `name` is `name` (a parameter, or a named nested object).
    fn param(&self, id: NodeId, name: &str) -> Option<NodeId> {
        self.child(id, |c| self.attr(c, "name") == Some(name))
    }

    /// The first nested texture of `id`, given in place or by reference.
    fn child_texture(&self, id: NodeId) -> Option<NodeId> {
        self.child(id, |c| self.tag(c) == "texture" || self.tag(c) == "ref")
    }

    fn remove_child(&mut self, parent: NodeId, child: NodeId) {
        self.doc.nodes[parent as usize]
            .children
            .retain(|&c| c != child);
    }

    /// Removes the parameter `name` of `id`, returning it.
    fn take(&mut self, id: NodeId, name: &str) -> Option<NodeId> {
        let p = self.param(id, name)?;
        self.remove_child(id, p);
        Some(p)
    }

    /// A new element `<tag a="v" …>` with `children`, placed where `like` is written.
    fn new_node(
        &mut self,
        like: NodeId,
        tag: &str,
        attrs: &[(&str, &str)],
        children: Vec<NodeId>,
    ) -> NodeId {
        let (file, at, path) = {
            let n = self.node(like);
            (n.file, n.at, n.path.clone())
        };
        let id = self.doc.nodes.len() as NodeId;
        self.doc.nodes.push(Node {
            tag: tag.to_string(),
            attrs: attrs
                .iter()
                .map(|(name, value)| Attr {
                    name: (*name).to_string(),
                    value: (*value).to_string(),
                    name_at: at,
                    value_at: at,
                    written: None,
                })
                .collect(),
            children,
            file,
            at,
            path,
            text: None,
        });
        self.visited.insert(id);
        id
    }

    /// Adds `<tag name=".." value=".."/>` to `id`, placed at `like`.
    fn add_param(&mut self, id: NodeId, like: NodeId, tag: &str, name: &str, value: &str) {
        let p = self.new_node(like, tag, &[("name", name), ("value", value)], Vec::new());
        self.doc.nodes[id as usize].children.push(p);
    }

    /// The element `id` names when it is a `<ref>`, else `id` itself.
    fn resolved(&self, id: NodeId) -> NodeId {
        if self.tag(id) == "ref" {
            if let Some(&target) = self.attr(id, "id").and_then(|name| self.doc.ids.get(name)) {
                return target;
            }
        }
        id
    }

    // ---- places and messages ----

    /// Where the element is (its `<`).
    fn loc(&self, id: NodeId) -> Loc {
        let n = self.node(id);
        Loc {
            file: n.file,
            offset: n.at,
            field: n.path.clone(),
        }
    }

    /// Where the value of the attribute `name` is, or the element when it has none.
    fn attr_loc(&self, id: NodeId, name: &str) -> Loc {
        let mut loc = self.loc(id);
        if let Some(a) = self.node(id).attrs.iter().find(|a| a.name == name) {
            loc.offset = a.value_at;
        }
        loc
    }

    fn problem(&self, id: NodeId, message: impl Into<String>) -> Problem {
        self.loc(id).problem(message)
    }

    fn warn(&mut self, id: NodeId, message: impl Into<String>) {
        let loc = self.loc(id);
        self.warnings.push((loc, message.into()));
    }

    /// `<bsdf type="coating">` (as written), for messages.
    fn describe(&self, id: NodeId) -> String {
        let kind = self
            .doc
            .legacy_types
            .get(&id)
            .cloned()
            .unwrap_or_else(|| self.kind(id));
        if kind.is_empty() {
            format!("<{}>", self.tag(id))
        } else {
            format!("<{} type=\"{kind}\">", self.tag(id))
        }
    }

    /// The parameter's name as a 0.6 file spells it (`strict_normals` → `strictNormals`), for
    /// messages.
    fn written_name(&self, id: NodeId) -> String {
        let name = self.attr(id, "name").unwrap_or("");
        camel_case(name)
    }

    // ---- values of parameters ----

    /// The number a `<float>` or `<integer>` parameter holds.
    fn number(&self, p: NodeId) -> Read<f64> {
        let tag = self.tag(p);
        let value = self.attr(p, "value").unwrap_or("");
        if !matches!(tag, "float" | "integer") {
            return Err(self.problem(
                p,
                format!(
                    "`{}` must be a <float> here, found a <{tag}>",
                    self.written_name(p)
                ),
            ));
        }
        self.attr_number(p, "value", value)
    }

    /// The attribute `name` of `id`, whose text is `value`, as a finite number.
    fn attr_number(&self, id: NodeId, name: &str, value: &str) -> Read<f64> {
        finite(value.trim()).ok_or_else(|| {
            self.attr_loc(id, name)
                .problem(format!("`{name}` must be a number, found {value:?}"))
        })
    }

    /// The number of the parameter `name` of `id`, if it is given.
    fn number_param(&self, id: NodeId, name: &str) -> Read<Option<(f64, NodeId)>> {
        match self.param(id, name) {
            None => Ok(None),
            Some(p) => Ok(Some((self.number(p)?, p))),
        }
    }

    /// The string value of the parameter `name` of `id`, if it is a `<string>`.
    fn string_param(&self, id: NodeId, name: &str) -> Option<(String, NodeId)> {
        let p = self.param(id, name)?;
        (self.tag(p) == "string").then(|| (self.attr(p, "value").unwrap_or("").to_string(), p))
    }

    /// Removes the parameters `names` of `id` that are given (they choose how an algorithm
    /// samples, not what it computes), with one warning at the first naming them all and `why`.
    fn drop_sampling_params(&mut self, id: NodeId, names: &[&str], why: &str) {
        let given: Vec<NodeId> = names.iter().filter_map(|n| self.param(id, n)).collect();
        let Some(&first) = given.first() else {
            return;
        };
        let list: Vec<String> = given
            .iter()
            .map(|&p| format!("`{}`", self.written_name(p)))
            .collect();
        for p in &given {
            self.remove_child(id, *p);
        }
        let what = self.describe(id);
        self.warn(
            first,
            format!(
                "{} of {what} {} not used: {why}",
                list.join(", "),
                if list.len() == 1 { "is" } else { "are" }
            ),
        );
    }
}

/// `snake_case` → `camelCase`, the spelling of a 0.6 file (for messages only).
fn camel_case(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut upper = false;
    for c in name.chars() {
        if c == '_' {
            upper = true;
        } else if upper {
            out.push(c.to_ascii_uppercase());
            upper = false;
        } else {
            out.push(c);
        }
    }
    match out.as_str() {
        "intIor" => "intIOR".to_string(),
        "extIor" => "extIOR".to_string(),
        _ => out,
    }
}

/// A number as the scene text writes it back (the shortest form that reads back exactly).
fn num(v: f64) -> String {
    format!("{}", v as f32)
}

#[cfg(test)]
mod tests {
    use super::camel_case;

    #[test]
    fn names_are_shown_as_a_0_6_file_spells_them() {
        assert_eq!(camel_case("strict_normals"), "strictNormals");
        assert_eq!(camel_case("int_ior"), "intIOR");
        assert_eq!(camel_case("uoffset"), "uoffset");
    }
}
