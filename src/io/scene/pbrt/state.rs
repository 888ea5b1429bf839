//! The reader's state: the graphics state pbrt's directives change and `AttributeBegin` saves,
//! and everything read so far (options, materials, textures, objects, lights, object
//! definitions). Its own file, below the files that read directives into it, so that none of
//! them imports another.

use super::sources::{Source, Sources};
use crate::color::Rgb;
use crate::filter::Filter;
use crate::geometry::shape::Shape;
use crate::light::Light;
use crate::material::Material;
use crate::plugin::Site;
use crate::scene::{Integrator, Object};
use crate::texture::Texture;
use glam::Mat4;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// pbrt's graphics state: what `AttributeBegin` saves.
#[derive(Clone, Debug)]
pub(super) struct State {
    /// The current transform (object to world after `WorldBegin`).
    pub ctm: Mat4,
    /// Its inverse, kept exactly as pbrt keeps it (a `LookAt`'s is its camera-to-world).
    pub inverse: Mat4,
    /// `ReverseOrientation` in force.
    pub reverse: bool,
    /// The current material (`None`: pbrt's default, a diffuse of reflectance 0.5).
    pub material: Option<Current>,
    /// The current area light.
    pub area: Option<AreaSpec>,
}

/// What a block start saved, to be restored at its end.
pub(super) struct Saved {
    pub state: State,
    /// Where the block starts.
    pub site: Site,
    /// The directive that opened it.
    pub opened_by: &'static str,
}

/// An object definition (`ObjectBegin`): its shapes, each with its material.
pub(super) type Definition = Vec<(Arc<Shape>, usize)>;

/// The scene being read.
pub(super) struct Reader {
    pub sources: Sources,
    /// What was approximated, and where.
    pub warnings: Vec<(Site, String)>,
    pub state: State,
    pub stack: Vec<Saved>,
    /// The named coordinate systems, each a transform and its inverse.
    pub named_cs: HashMap<String, (Mat4, Mat4)>,
    /// Whether `WorldBegin` has been read.
    pub world: bool,
    /// The camera, film, sampler, filter and integrator.
    pub options: Options,
    pub materials: Library,
    pub textures: Textures,
    pub objects: Vec<Object>,
    pub lights: Vec<Light>,
    /// The object definitions, by name, with where each begins.
    pub instances: HashMap<String, (Arc<Definition>, Site)>,
    /// The definition being read, if inside `ObjectBegin`.
    pub building: Option<(String, Definition, Site)>,
}

impl Reader {
    /// A reader of the scene file `file` whose text is `text`.
    pub fn new(file: &Path, text: String) -> Self {
        let base = file.parent().map(Path::to_path_buf).unwrap_or_default();
        Self {
            sources: Sources {
                files: vec![Source {
                    path: file.to_path_buf(),
                    text,
                }],
                base,
            },
            warnings: Vec::new(),
            state: State {
                ctm: Mat4::IDENTITY,
                inverse: Mat4::IDENTITY,
                reverse: false,
                material: None,
                area: None,
            },
            stack: Vec::new(),
            named_cs: HashMap::new(),
            world: false,
            options: Options::default(),
            materials: Library::default(),
            textures: Textures::default(),
            objects: Vec::new(),
            lights: Vec::new(),
            instances: HashMap::new(),
            building: None,
        }
    }

    /// Records that the setting at `site` is approximated, and how.
    pub fn warn(&mut self, site: &Site, message: impl Into<String>) {
        self.warnings.push((site.clone(), message.into()));
    }
}

/// What the options before `WorldBegin` set.
#[derive(Debug, Default)]
pub(super) struct Options {
    pub camera: Option<CameraSpec>,
    /// Film size and crop: width, height, crop window fractions.
    pub film: Option<Film>,
    pub spp: Option<u32>,
    pub seed: Option<u64>,
    pub filter: Option<Filter>,
    pub integrator: Option<IntegratorSpec>,
}

#[derive(Debug)]
pub(super) struct CameraSpec {
    pub world_from_camera: Mat4,
    pub projection: CameraKind,
    pub at: Site,
}

#[derive(Debug)]
pub(super) enum CameraKind {
    Perspective {
        fov: f32,
        lens_radius: f32,
        focal_distance: f32,
    },
    Orthographic,
}

#[derive(Debug)]
pub(super) struct Film {
    pub width: u32,
    pub height: u32,
    /// The crop window (x0, x1, y0, y1) as fractions, if not the whole film.
    pub crop: Option<[f32; 4]>,
}

#[derive(Debug)]
pub(super) struct IntegratorSpec {
    pub integrator: Integrator,
    pub name: String,
    pub max_depth: i64,
    pub photons_per_pass: Option<u64>,
    pub radius: Option<f32>,
}

/// An `AreaLightSource "diffuse"` in force: the radiance it gives each later shape.
#[derive(Clone, Debug)]
pub(super) struct AreaSpec {
    /// `L · scale` in RGB.
    pub radiance: Rgb,
    /// `power`, if given: the radiance is then rescaled by each shape's area.
    pub power: Option<f32>,
}

/// The material of the graphics state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Current {
    /// A material of the scene, by index.
    Index(usize),
    /// pbrt's `interface`: no surface at all, only a boundary between media.
    Interface,
}

/// The materials read so far.
#[derive(Debug, Default)]
pub(super) struct Library {
    pub materials: Vec<Material>,
    /// Whether each material reads a varying texture.
    pub textured: Vec<bool>,
    pub named: HashMap<String, (Current, Site)>,
    /// pbrt's default material, once needed.
    pub default: Option<usize>,
}

/// A texture's value: a constant (what pbrt's `constant`, and `scale` or `mix` of constants,
/// are) or one of caustic's textures.
#[derive(Clone, Debug)]
pub(super) enum TexValue {
    /// The same everywhere.
    Constant(Rgb),
    /// Varies over the surface.
    Texture(Arc<Texture>),
}

/// The named textures, in pbrt's two name spaces.
#[derive(Debug, Default)]
pub(super) struct Textures {
    pub spectrum: HashMap<String, TexValue>,
    pub float: HashMap<String, TexValue>,
}
