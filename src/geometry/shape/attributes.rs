//! Named per-vertex and per-face values carried by a mesh (Mitsuba 3's mesh attributes), such
//! as a PLY file's vertex colours, for the `mesh_attribute` texture.
//!
//! An attribute has one or three channels (Mitsuba evaluates no other size) and is named as
//! Mitsuba names it: `vertex_...` for one value a vertex, interpolated across a triangle with
//! the hit's barycentric weights, `face_...` for one value a face, constant over each of its
//! triangles.

use crate::geometry::Prim;

/// Where an attribute's values sit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttributeKind {
    /// One value per vertex, interpolated.
    Vertex,
    /// One value per triangle (a polygon's value is its triangles').
    Face,
}

impl AttributeKind {
    /// The prefix of the attribute's name (`vertex_`, `face_`), as Mitsuba requires.
    pub fn prefix(self) -> &'static str {
        match self {
            AttributeKind::Vertex => "vertex_",
            AttributeKind::Face => "face_",
        }
    }

    /// What a value is attached to, for messages (`vertex`, `face`).
    pub fn noun(self) -> &'static str {
        match self {
            AttributeKind::Vertex => "vertex",
            AttributeKind::Face => "face",
        }
    }
}

/// One named attribute: `channels` (1 or 3) floats for each vertex or face, in input order
/// (a mesh keeps face attributes in the order of its tree once built).
#[derive(Clone, Debug, PartialEq)]
pub struct Attribute {
    /// The name, beginning with its kind's prefix (`vertex_color`, `face_weight`).
    pub name: String,
    /// Per vertex or per face.
    pub kind: AttributeKind,
    /// 1 or 3.
    pub channels: usize,
    /// `channels` values per vertex or face, one after another.
    pub values: Vec<f32>,
}

impl Attribute {
    /// An attribute of `values` (`channels` per element).
    pub fn new(
        name: impl Into<String>,
        kind: AttributeKind,
        channels: usize,
        values: Vec<f32>,
    ) -> Self {
        Self {
            name: name.into(),
            kind,
            channels,
            values,
        }
    }

    /// How many vertices or faces the values cover.
    pub fn len(&self) -> usize {
        self.values.len() / self.channels.max(1)
    }

    /// Whether there are no values.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The value of element `i` as three channels (a one-channel value repeated).
    #[inline]
    pub fn get(&self, i: usize) -> [f32; 3] {
        if self.channels == 1 {
            [self.values[i]; 3]
        } else {
            let v = &self.values[3 * i..3 * i + 3];
            [v[0], v[1], v[2]]
        }
    }

    /// The value at a hit on triangle `prim.index` whose corners are the vertices `corners`:
    /// a vertex attribute's barycentric interpolation, a face attribute's value.
    #[inline]
    pub fn eval(&self, corners: [u32; 3], prim: &Prim) -> [f32; 3] {
        match self.kind {
            AttributeKind::Face => self.get(prim.index as usize),
            AttributeKind::Vertex => {
                let [b1, b2] = prim.b;
                let b0 = 1.0 - b1 - b2;
                let [v0, v1, v2] = corners.map(|k| self.get(k as usize));
                std::array::from_fn(|c| v0[c] * b0 + v1[c] * b1 + v2[c] * b2)
            }
        }
    }
}
