//! The state of the Mitsuba reader: what it has read so far (materials, textures, media,
//! shape groups, by the element that gives them, so that references share them) and what it
//! has warned of. The plugin readers (`bsdf.rs`, `shape.rs`, `texture.rs`...) extend
//! [`Reader`] with a method each; `mod.rs` makes one and calls [`Reader::scene`]. Kept in a
//! file of its own so that the plugin readers and `mod.rs` never import each other.

use super::document::{Loc, MAX_NESTING, NodeId};
use super::xml::{El, Read};
use crate::geometry::shape::Shape;
use crate::light::Light;
use crate::material::Material;
use crate::scene::Object;
use crate::texture::{AttributeUse, Texture};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

/// The shapes of a `shapegroup`, in its own space: each shared shape with its material.
pub(super) type Group = Arc<Vec<(Arc<Shape>, usize)>>;

/// A `mesh_attribute` texture read on a BSDF parameter: the texture, how the parameter reads
/// it, where the parameter is given (the `<texture>` or `<ref>` on the BSDF), and, for one
/// nested in another texture (a checkerboard's `color0`), where the `mesh_attribute` itself is.
#[derive(Clone)]
pub(super) struct AttributeUseAt {
    pub(super) texture: Arc<Texture>,
    pub(super) usage: AttributeUse,
    pub(super) loc: Loc,
    pub(super) nested_at: Option<Loc>,
}

/// The scene being built.
pub(super) struct Reader {
    pub(super) materials: Vec<Material>,
    /// The material read from each `<bsdf>` element, so that references share it.
    pub(super) material_of: HashMap<NodeId, usize>,
    /// The `<bsdf>` and `<texture>` elements being read, to catch references that loop.
    pub(super) reading: HashSet<NodeId>,
    /// Mitsuba's default for shapes without a BSDF (diffuse, reflectance 0.5), once needed.
    pub(super) default_material: Option<usize>,
    /// Mitsuba 3's default for emitting shapes without a BSDF (diffuse, reflectance 0), once
    /// needed.
    pub(super) black_material: Option<usize>,
    pub(super) objects: Vec<Object>,
    pub(super) lights: Vec<Light>,
    /// What was approximated, and where.
    pub(super) warnings: Vec<(Loc, String)>,
    /// The shapes of each shapegroup read so far.
    pub(super) groups: HashMap<NodeId, Group>,
    /// The texture read from each `<texture>` element, so that references share it.
    pub(super) textures: HashMap<NodeId, std::sync::Arc<crate::texture::Texture>>,
    /// The `mesh_attribute` textures read on BSDF parameters, in reading order, with how each
    /// is read and where it is given: those read while a `<bsdf>` is read are its material's.
    pub(super) attribute_uses: Vec<AttributeUseAt>,
    /// The `mesh_attribute` textures of each material (by index), which its shapes bind.
    pub(super) material_attributes: HashMap<usize, Vec<AttributeUseAt>>,
    /// Where each `mesh_attribute` texture (by its address) is written.
    pub(super) attribute_sites: HashMap<usize, Loc>,
    /// The shape each bound `mesh_attribute` texture (by its address) was bound to first.
    pub(super) attribute_shapes: HashMap<usize, Loc>,
    /// Each area `<emitter>` a shape emits by (nested in it or named by its `<ref>`), and
    /// where: an area emitter belongs to one shape.
    pub(super) area_users: HashMap<NodeId, Loc>,
    /// The `<sampler>`, `<film>` and `<rfilter>` elements the sensor used, so that those
    /// defined at the top level can be checked to be named by it.
    pub(super) render_parts_used: HashSet<NodeId>,
    /// The participating media read so far.
    pub(super) media: Vec<crate::medium::Medium>,
    /// The medium read from each `<medium>` element, so that references share it.
    pub(super) medium_of: HashMap<NodeId, u32>,
    /// The medium the sensor is in (its `exterior`).
    pub(super) camera_medium: Option<u32>,
}

impl Reader {
    /// A reader that has read nothing yet, with the warnings of the Mitsuba 0.x upgrade.
    pub(super) fn new(warnings: Vec<(Loc, String)>) -> Self {
        Self {
            materials: Vec::new(),
            material_of: HashMap::new(),
            reading: HashSet::new(),
            default_material: None,
            black_material: None,
            objects: Vec::new(),
            lights: Vec::new(),
            warnings,
            groups: HashMap::new(),
            textures: HashMap::new(),
            area_users: HashMap::new(),
            render_parts_used: HashSet::new(),
            attribute_uses: Vec::new(),
            material_attributes: HashMap::new(),
            attribute_sites: HashMap::new(),
            attribute_shapes: HashMap::new(),
            media: Vec::new(),
            medium_of: HashMap::new(),
            camera_medium: None,
        }
    }

    /// Reads `el` by `read`, refusing a `<ref>` cycle through it and chains of references
    /// deeper than [`MAX_NESTING`] (`nesting` names in that message what nests: `<bsdf>s`).
    pub(super) fn guarded<T>(
        &mut self,
        el: El,
        nesting: &str,
        read: impl FnOnce(&mut Self) -> Read<T>,
    ) -> Read<T> {
        if !self.reading.insert(el.id()) {
            return Err(el.problem(format!(
                "this <{}> refers to itself through <ref>s",
                el.tag()
            )));
        }
        if self.reading.len() > MAX_NESTING {
            self.reading.remove(&el.id());
            return Err(el.problem(format!(
                "{nesting} nest more than {MAX_NESTING} deep through <ref>s, the limit for a scene"
            )));
        }
        let result = read(self);
        self.reading.remove(&el.id());
        result
    }

    /// Records that the setting at `loc` is approximated, and how.
    pub(super) fn warn(&mut self, loc: &Loc, message: impl Into<String>) {
        self.warnings.push((loc.clone(), message.into()));
    }
}
