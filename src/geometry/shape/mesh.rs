//! Triangle meshes: world-space triangles under their own bounding volume hierarchy.
//!
//! Rays meet triangles by the watertight test of Woop, Benthin and Wald ("Watertight
//! ray/triangle intersection", JCGT 2013): vertices are moved into a frame where the ray runs
//! along +z, and a point is inside when three edge functions share a sign. Each edge function
//! depends only on the edge's two (transformed) vertices, so two triangles sharing an edge agree
//! on which side of it a ray passes, and no ray slips between them.

use super::attributes::{Attribute, AttributeKind};
use crate::geometry::bvh::Bvh;
use crate::geometry::{Aabb, Hit, Prim, Ray, SurfaceCoords, Transform, Vec2, Vec3};
use glam::Mat3A;
use std::fmt;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

/// Most triangles in one leaf of a mesh's tree.
const MAX_LEAF: usize = 4;

/// Relative error, in units of the coordinates' magnitude, of a triangle crossing met
/// head-on: a few roundings of the vertices, the origin and the sheared products (8 ulps).
const TIE: f32 = 8.0 * f32::EPSILON;

/// Why a mesh could not be built or loaded.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The mesh file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The mesh file is not a valid mesh of its format.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line of the fault, where the format is text and the line is known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// The mesh data of a file are inconsistent (see the inner error).
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with its data.
        source: Box<MeshError>,
    },
    /// There are no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {index}, but there are only {vertices} vertices")]
    IndexOutOfRange {
        /// The triangle, counted from 0 in input order.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
    /// The normals do not match the vertices one to one.
    #[error("{normals} vertex normals for {vertices} vertices: there must be one per vertex")]
    NormalCount {
        /// How many normals were given.
        normals: usize,
        /// How many vertices there are.
        vertices: usize,
    },
    /// The texture coordinates do not match the vertices one to one.
    #[error("{uvs} texture coordinates for {vertices} vertices: there must be one per vertex")]
    UvCount {
        /// How many texture coordinates were given.
        uvs: usize,
        /// How many vertices there are.
        vertices: usize,
    },
    /// A vertex position, normal or texture coordinate is infinite or NaN.
    #[error("vertex {index} has a non-finite {what}")]
    NonFinite {
        /// The vertex, counted from 0.
        index: usize,
        /// `position`, `normal` or `texture coordinate`.
        what: &'static str,
    },
    /// A mesh attribute is malformed (see the message).
    #[error("attribute `{name}`: {message}")]
    Attribute {
        /// The attribute's name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// More vertices than 32-bit indices can address.
    #[error("{vertices} vertices: at most 2^32 - 1 are supported")]
    TooLarge {
        /// How many vertices there are.
        vertices: usize,
    },
}

/// A triangle mesh in world space, with optional per-vertex normals for smooth shading.
///
/// Cheap to clone: the data sit behind an [`Arc`] and are never changed after construction.
/// The triangles are stored in the order of the mesh's tree, not the order they were given in.
#[derive(Clone)]
pub struct Mesh {
    data: Arc<MeshData>,
}

struct MeshData {
    positions: Vec<Vec3>,
    /// Unit (or zero, where the input had no usable normal) world-space vertex normals.
    normals: Option<Vec<Vec3>>,
    /// Per-vertex texture coordinates, if the input had them.
    uvs: Option<Vec<Vec2>>,
    /// Named per-vertex and per-face values (face ones in tree order).
    attributes: Vec<Attribute>,
    /// Whether the transform mirrored the mesh, so that [`Mesh::new`] swapped each triangle's
    /// corners 1 and 2: the fallback parameterisation of a mesh without texture coordinates
    /// is in the input's corner order.
    mirrored: bool,
    /// Vertex indices of each triangle, in tree order, wound counter-clockwise seen from the
    /// side the geometric normal points to.
    indices: Vec<[u32; 3]>,
    /// The triangles' corners, in tree order, so that traversal reads one contiguous record;
    /// packed, 36 bytes a triangle (the SIMD `Vec3` pads each corner to 16 bytes): on a mesh
    /// of millions of triangles, traversal is bound by the memory it reads. Read through
    /// [`MeshData::corners`].
    corners: Vec<[glam::Vec3; 3]>,
    bvh: Bvh,
    bounds: Aabb,
    /// Whether the surface is closed and consistently oriented; computed on first request.
    closed: OnceLock<bool>,
    /// Cumulative areas for sampling; built on first request (only emitters need it).
    areas: OnceLock<AreaTable>,
    /// The file the mesh was read from, if any: an input a render must not write over.
    source: Option<std::path::PathBuf>,
}

impl MeshData {
    /// The corners of triangle `i` (in tree order), unpacked for SIMD arithmetic.
    #[inline(always)]
    fn corners(&self, i: usize) -> [Vec3; 3] {
        self.corners[i].map(Vec3::from)
    }
}

/// Triangle areas, summed: for picking a triangle in proportion to its area.
struct AreaTable {
    /// `cdf[i]`: the area of triangles `0..=i` over the total.
    cdf: Vec<f32>,
    total: f32,
}

impl Mesh {
    /// A mesh of `indices` into `positions` (with one normal per position, if any), placed by
    /// `transform`.
    ///
    /// A transform that mirrors (negative determinant) would turn the triangles' winding, and
    /// with it their normals, inwards; the winding is reversed to keep them pointing out.
    /// Zero-length normals are kept and fall back to the geometric normal where they weigh.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        indices: Vec<[u32; 3]>,
        transform: &Transform,
    ) -> Result<Mesh, MeshError> {
        Self::with_uvs(positions, normals, None, indices, transform)
    }

    /// [`Mesh::new`] with per-vertex texture coordinates (one per position), if any.
    pub fn with_uvs(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
        transform: &Transform,
    ) -> Result<Mesh, MeshError> {
        Self::with_attributes(positions, normals, uvs, indices, Vec::new(), transform)
    }

    /// [`Mesh::with_uvs`] with named attributes: a vertex attribute has one value per
    /// position, a face attribute one per triangle of `indices`; each has 1 or 3 channels, a
    /// name that begins with `vertex_` or `face_` as its kind, and finite values.
    pub fn with_attributes(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
        attributes: Vec<Attribute>,
        transform: &Transform,
    ) -> Result<Mesh, MeshError> {
        check_mesh(
            &positions,
            normals.as_deref(),
            uvs.as_deref(),
            &indices,
            &attributes,
        )?;
        let positions: Vec<Vec3> = positions
            .into_iter()
            .map(|p| transform.point_to_world(p))
            .collect();
        let normals = normals.map(|n| {
            n.into_iter()
                .map(|n| {
                    if n == Vec3::ZERO {
                        n
                    } else {
                        transform.normal_to_world(n)
                    }
                })
                .collect()
        });
        let mirrored = transform.matrix().matrix3.determinant() < 0.0;
        let indices: Vec<[u32; 3]> = if mirrored {
            indices.into_iter().map(|[a, b, c]| [a, c, b]).collect()
        } else {
            indices
        };

        let corners_of = |t: &[u32; 3]| t.map(|i| positions[i as usize]);
        let boxes: Vec<Aabb> = indices
            .iter()
            .map(|t| corners_of(t).into_iter().fold(Aabb::EMPTY, Aabb::grow))
            .collect();
        let bounds = boxes.iter().copied().fold(Aabb::EMPTY, Aabb::union);
        let bvh = Bvh::build(&boxes, MAX_LEAF);
        let indices: Vec<[u32; 3]> = bvh.order().iter().map(|&i| indices[i as usize]).collect();
        let corners = indices
            .iter()
            .map(|t| corners_of(t).map(glam::Vec3::from))
            .collect();
        let attributes = in_bvh_order(attributes, bvh.order());
        Ok(Mesh {
            data: Arc::new(MeshData {
                positions,
                normals,
                uvs,
                attributes,
                mirrored,
                indices,
                corners,
                bvh,
                bounds,
                closed: OnceLock::new(),
                areas: OnceLock::new(),
                source: None,
            }),
        })
    }

    /// The mesh, recorded as read from `path` (see [`Mesh::source`]). For a mesh fresh from
    /// [`Mesh::new`]; one already shared by clones (whose data never change) is left as it is.
    pub fn with_source(mut self, path: &std::path::Path) -> Self {
        if let Some(data) = Arc::get_mut(&mut self.data) {
            data.source = Some(path.to_path_buf());
        }
        self
    }

    /// The file the mesh was read from, if it was read from one.
    pub fn source(&self) -> Option<&std::path::Path> {
        self.data.source.as_deref()
    }

    /// World-space vertex positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.data.positions
    }

    /// World-space unit vertex normals (zero where the input had none usable), if given.
    pub fn normals(&self) -> Option<&[Vec3]> {
        self.data.normals.as_deref()
    }

    /// Per-vertex texture coordinates, if given.
    pub fn uvs(&self) -> Option<&[Vec2]> {
        self.data.uvs.as_deref()
    }

    /// The named attributes (a face attribute's values in the order of the mesh's tree).
    pub fn attributes(&self) -> &[Attribute] {
        &self.data.attributes
    }

    /// The index in [`Mesh::attributes`] of the attribute called `name`, if there is one.
    pub fn attribute_index(&self, name: &str) -> Option<usize> {
        self.data.attributes.iter().position(|a| a.name == name)
    }

    /// Attribute `index` at a hit `prim` on this mesh, as three channels (a one-channel
    /// attribute repeated): a vertex attribute interpolated with the hit's barycentric
    /// weights, a face attribute the value of the triangle hit (Mitsuba's `eval_attribute`).
    #[inline]
    pub fn eval_attribute(&self, index: usize, prim: &Prim) -> [f32; 3] {
        let d = &*self.data;
        d.attributes[index].eval(d.indices[prim.index as usize], prim)
    }

    /// Vertex indices of each triangle, in the order of the mesh's tree, wound
    /// counter-clockwise seen from the side the geometric normal points to.
    pub fn indices(&self) -> &[[u32; 3]] {
        &self.data.indices
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.data.indices.len()
    }

    /// Nodes of the mesh's tree (a measure of its memory and build effort).
    pub fn bvh_node_count(&self) -> usize {
        self.data.bvh.node_count()
    }

    /// World-space bounds of the triangles.
    pub fn bounds(&self) -> Aabb {
        self.data.bounds
    }

    /// Whether the surface encloses a volume: every edge is shared by exactly two triangles
    /// that traverse it in opposite directions (closed, manifold, consistently oriented).
    /// Vertices are matched by position, so seams where a file repeats a vertex with another
    /// normal do not open the surface. Computed once, on the first call.
    pub fn is_closed(&self) -> bool {
        *self.data.closed.get_or_init(|| is_closed(self))
    }

    /// Nearest hit in `(0, t_max)`.
    ///
    /// Where a ray crosses an edge, the two triangles' crossings are equal up to their
    /// rounding, and their order is noise. Yet one may face the ray (the ray enters there) and
    /// the other not (it leaves), and the renderer tells the two apart by the normal; and one
    /// may be met at a grazing angle, where its distance is ill-conditioned. So among crossings
    /// equal within their error bounds (`Candidate::ties`) the one facing the ray wins, and
    /// then the one met more squarely: a ray grazing an edge, or entering a face next to one,
    /// is reported entering, with a well-placed point, as by the analytic box's slab test.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let d = &*self.data;
        let sheared = ShearedRay::new(ray);
        let scale = ray.origin.abs().max_element();
        let mut best: Option<Candidate> = None;
        d.bvh.traverse(ray, t_max, |range, mut limit| {
            for i in range {
                let corners = d.corners(i);
                let Some(h) = sheared.intersect(&corners, limit) else {
                    continue;
                };
                let c = Candidate::new(i, h, &corners, ray, scale);
                if best.as_ref().is_none_or(|b| c.beats(b)) {
                    // Leave room for a crossing tied with this one.
                    limit = t_max.min(c.hit.t + c.error);
                    best = Some(c);
                }
            }
            limit
        });
        best.map(|c| self.hit(&c, ray))
    }

    /// Whether any triangle lies along `ray` in `(0, t_max)`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let d = &*self.data;
        let sheared = ShearedRay::new(ray);
        d.bvh.any(ray, t_max, |range| {
            range
                .into_iter()
                .any(|i| sheared.intersect(&d.corners(i), t_max).is_some())
        })
    }

    /// The full hit record of a chosen crossing.
    fn hit(&self, c: &Candidate, ray: &Ray) -> Hit {
        let d = &*self.data;
        let (i, h, normal) = (c.triangle, &c.hit, c.normal);
        let [b0, b1, b2] = h.barycentric;
        // The point on the ray, moved onto the triangle's plane. Both it and the barycentric
        // combination of the corners are ill-conditioned for a grazing ray, but this one
        // errs along the plane and stays on the ray (to the small distance moved), while the
        // barycentric one errs across the ray.
        let q = ray.at(h.t);
        let point = q - normal * normal.dot(q - d.corners(i)[0]);
        let shading_normal = match &d.normals {
            Some(n) => {
                let [i0, i1, i2] = d.indices[i].map(|k| k as usize);
                let s = n[i0] * b0 + n[i1] * b1 + n[i2] * b2;
                let s = s.normalize_or(normal);
                if s.dot(normal) < 0.0 { -s } else { s }
            }
            None => normal,
        };
        Hit {
            t: h.t,
            point,
            normal,
            shading_normal,
            prim: Prim {
                index: i as u32,
                b: [b1, b2],
            },
        }
    }

    /// Mitsuba's parameterisation at a hit on triangle `prim.index`: with texture
    /// coordinates, their barycentric interpolation, and ∂p/∂u, ∂p/∂v the solution of
    /// `p1 - p0 = Δu1 ∂p/∂u + Δv1 ∂p/∂v`, `p2 - p0 = Δu2 ∂p/∂u + Δv2 ∂p/∂v`. Without them (or
    /// where the triangle's uv are degenerate) Mitsuba 3.9's fallback: `uv` = the weights of
    /// the input's corners 1 and 2, ∂p/∂u = p1 - p0 and ∂p/∂v = p2 - p0, in the corner order
    /// the input gave.
    pub fn surface(&self, prim: &Prim) -> SurfaceCoords {
        let d = &*self.data;
        let i = prim.index as usize;
        let [b1, b2] = prim.b;
        let b0 = 1.0 - b1 - b2;
        let [p0, p1, p2] = d.corners(i);
        let (dp0, dp1) = (p1 - p0, p2 - p0);
        let fallback = || {
            if d.mirrored {
                // The input's corners 1 and 2 are stored swapped.
                SurfaceCoords {
                    uv: Vec2::new(b2, b1),
                    dpdu: dp1,
                    dpdv: dp0,
                }
            } else {
                SurfaceCoords {
                    uv: Vec2::new(b1, b2),
                    dpdu: dp0,
                    dpdv: dp1,
                }
            }
        };
        let Some(uvs) = &d.uvs else {
            return fallback();
        };
        let [t0, t1, t2] = d.indices[i].map(|k| uvs[k as usize]);
        let uv = t0 * b0 + t1 * b1 + t2 * b2;
        let (duv0, duv1) = (t1 - t0, t2 - t0);
        let det = duv0.x * duv1.y - duv0.y * duv1.x;
        if det == 0.0 {
            return SurfaceCoords { uv, ..fallback() };
        }
        let inv = det.recip();
        SurfaceCoords {
            uv,
            dpdu: (dp0 * duv1.y - dp1 * duv0.y) * inv,
            dpdv: (dp1 * duv0.x - dp0 * duv1.x) * inv,
        }
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.area_table().total
    }

    /// A point uniform by area with its geometric normal, from two uniform numbers in [0, 1):
    /// `u` picks a triangle in proportion to its area and, rescaled, serves again inside it.
    pub fn sample(&self, u: f32, v: f32) -> (Vec3, Vec3) {
        let hit = self.sample_hit(u, v);
        (hit.point, hit.normal)
    }

    /// The point [`Mesh::sample`] picks as a hit (`t` = 0) on its triangle, so that
    /// [`Mesh::surface`] finds its texture coordinates.
    pub fn sample_hit(&self, u: f32, v: f32) -> Hit {
        let table = self.area_table();
        let n = table.cdf.len();
        let i = table.cdf.partition_point(|&c| c <= u).min(n - 1);
        let lo = if i == 0 { 0.0 } else { table.cdf[i - 1] };
        let hi = table.cdf[i];
        let u = if hi > lo {
            ((u - lo) / (hi - lo)).clamp(0.0, 1.0 - f32::EPSILON / 2.0)
        } else {
            0.5
        };
        let [p0, p1, p2] = self.data.corners(i);
        // Uniform in the triangle (the square-root warp, Shirley and Chiu).
        let su = u.sqrt();
        let (b1, b2) = (1.0 - su, v * su);
        let point = p0 * (1.0 - b1 - b2) + p1 * b1 + p2 * b2;
        let normal = (p1 - p0).cross(p2 - p0).normalize_or(Vec3::Z);
        Hit {
            prim: Prim {
                index: i as u32,
                b: [b1, b2],
            },
            ..Hit::flat(0.0, point, normal)
        }
    }

    fn area_table(&self) -> &AreaTable {
        self.data.areas.get_or_init(|| {
            let mut sum = 0.0f64;
            let mut cdf: Vec<f32> = Vec::with_capacity(self.data.corners.len());
            let mut cumulative = Vec::with_capacity(self.data.corners.len());
            for i in 0..self.data.corners.len() {
                let [p0, p1, p2] = self.data.corners(i);
                sum += 0.5 * f64::from((p1 - p0).cross(p2 - p0).length());
                cumulative.push(sum);
            }
            cdf.extend(cumulative.iter().map(|&c| (c / sum) as f32));
            if let Some(last) = cdf.last_mut() {
                *last = 1.0;
            }
            AreaTable {
                cdf,
                total: sum as f32,
            }
        })
    }
}

impl PartialEq for Mesh {
    /// Equal when the geometry is: the tree and tables follow from it.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.data, &other.data)
            || (self.data.positions == other.data.positions
                && self.data.normals == other.data.normals
                && self.data.uvs == other.data.uvs
                && self.data.attributes == other.data.attributes
                && self.data.indices == other.data.indices)
    }
}

impl fmt::Debug for Mesh {
    /// A summary: a mesh may have millions of triangles.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Mesh")
            .field("triangles", &self.triangle_count())
            .field("vertices", &self.data.positions.len())
            .field("normals", &self.data.normals.is_some())
            .field("uvs", &self.data.uvs.is_some())
            .field(
                "attributes",
                &self
                    .data
                    .attributes
                    .iter()
                    .map(|a| &a.name)
                    .collect::<Vec<_>>(),
            )
            .field("bounds", &self.data.bounds)
            .finish()
    }
}

/// Checks what [`Mesh::with_attributes`] is given before it builds anything, so that a bad
/// file is a [`MeshError`] rather than a panic or a NaN in the render: a vertex count that fits
/// the `u32` indices, at least one triangle, finite positions, normals and texture coordinates
/// (one of each per position), valid attributes, and indices in range.
fn check_mesh(
    positions: &[Vec3],
    normals: Option<&[Vec3]>,
    uvs: Option<&[Vec2]>,
    indices: &[[u32; 3]],
    attributes: &[Attribute],
) -> Result<(), MeshError> {
    let vertices = positions.len();
    if u32::try_from(vertices).is_err() {
        return Err(MeshError::TooLarge { vertices });
    }
    if indices.is_empty() {
        return Err(MeshError::Empty);
    }
    if let Some(index) = positions.iter().position(|p| !p.is_finite()) {
        return Err(MeshError::NonFinite {
            index,
            what: "position",
        });
    }
    check_per_vertex(normals, vertices, Vec3::is_finite, "normal", |normals| {
        MeshError::NormalCount { normals, vertices }
    })?;
    check_per_vertex(
        uvs,
        vertices,
        Vec2::is_finite,
        "texture coordinate",
        |uvs| MeshError::UvCount { uvs, vertices },
    )?;
    check_attributes(attributes, vertices, indices.len())?;
    for (triangle, tri) in indices.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i as usize >= vertices) {
            return Err(MeshError::IndexOutOfRange {
                triangle,
                index,
                vertices,
            });
        }
    }
    Ok(())
}

/// Checks optional per-vertex `values` (normals or texture coordinates, `what` in the error):
/// one per position of the `vertices`, else the error `count` makes of their number, and each
/// `finite`.
fn check_per_vertex<T: Copy>(
    values: Option<&[T]>,
    vertices: usize,
    finite: fn(T) -> bool,
    what: &'static str,
    count: impl FnOnce(usize) -> MeshError,
) -> Result<(), MeshError> {
    let Some(values) = values else {
        return Ok(());
    };
    if values.len() != vertices {
        return Err(count(values.len()));
    }
    match values.iter().position(|&v| !finite(v)) {
        Some(index) => Err(MeshError::NonFinite { index, what }),
        None => Ok(()),
    }
}

/// The attributes with each face attribute's values put in the triangles' new `order` (the
/// BVH's, which the mesh stores its triangles in); a vertex attribute follows the positions,
/// which do not move.
fn in_bvh_order(attributes: Vec<Attribute>, order: &[u32]) -> Vec<Attribute> {
    attributes
        .into_iter()
        .map(|a| match a.kind {
            AttributeKind::Vertex => a,
            AttributeKind::Face => {
                let values = order
                    .iter()
                    .flat_map(|&i| {
                        let i = i as usize * a.channels;
                        a.values[i..i + a.channels].iter().copied()
                    })
                    .collect();
                Attribute { values, ..a }
            }
        })
        .collect()
}

/// Checks attributes against a mesh of `vertices` vertices and `triangles` triangles.
fn check_attributes(
    attributes: &[Attribute],
    vertices: usize,
    triangles: usize,
) -> Result<(), MeshError> {
    for (k, a) in attributes.iter().enumerate() {
        let fail = |message: String| MeshError::Attribute {
            name: a.name.clone(),
            message,
        };
        if !a.name.starts_with(a.kind.prefix()) {
            return Err(fail(format!(
                "a {} attribute's name must begin with `{}`",
                a.kind.noun(),
                a.kind.prefix()
            )));
        }
        if attributes[..k].iter().any(|b| b.name == a.name) {
            return Err(fail("given twice".into()));
        }
        if a.channels != 1 && a.channels != 3 {
            return Err(fail(format!(
                "{} channels: an attribute has 1 or 3",
                a.channels
            )));
        }
        let (count, what) = match a.kind {
            AttributeKind::Vertex => (vertices, "vertices"),
            AttributeKind::Face => (triangles, "triangles"),
        };
        if a.values.len() != count * a.channels {
            return Err(fail(format!(
                "{} values for {count} {what} of {} channel(s)",
                a.values.len(),
                a.channels
            )));
        }
        if let Some(i) = a.values.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!(
                "{} {} has a non-finite value",
                a.kind.noun(),
                i / a.channels
            )));
        }
    }
    Ok(())
}

/// Smooth vertex normals for a mesh that has none, as Mitsuba computes them
/// (`Mesh::recompute_vertex_normals`, after Thürmer and Wüthrich, "Computing vertex normals
/// from polygonal facets", JGT 1998): each triangle adds its unit normal, weighted by its angle
/// at the vertex, to each of its three vertices. The weights make the result independent of
/// how a surface is cut into triangles (a fan of thin slivers weighs what one wide triangle
/// does). Triangles without area add nothing; a vertex only they touch gets a zero normal
/// (which shading replaces by the triangle's own).
pub fn angle_weighted_normals(positions: &[Vec3], indices: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for tri in indices {
        let v = tri.map(|i| positions[i as usize]);
        let Some(n) = (v[1] - v[0]).cross(v[2] - v[0]).try_normalize() else {
            continue;
        };
        for k in 0..3 {
            let a = (v[(k + 1) % 3] - v[k]).normalize_or_zero();
            let b = (v[(k + 2) % 3] - v[k]).normalize_or_zero();
            normals[tri[k] as usize] += n * unit_angle(a, b);
        }
    }
    for n in &mut normals {
        *n = n.normalize_or_zero();
    }
    normals
}

/// The angle between unit vectors, accurate near 0 and π (Mitsuba's `unit_angle`).
fn unit_angle(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) < 0.0 {
        std::f32::consts::PI - 2.0 * ((a + b).length() * 0.5).min(1.0).asin()
    } else {
        2.0 * ((a - b).length() * 0.5).min(1.0).asin()
    }
}

/// Whether every directed edge of `mesh` (vertices matched by position) has exactly one twin
/// running the other way and no duplicate.
fn is_closed(mesh: &Mesh) -> bool {
    let d = &*mesh.data;
    let mut ids = std::collections::HashMap::with_capacity(d.positions.len());
    let weld: Vec<u32> = d
        .positions
        .iter()
        .map(|p| {
            let key = p.to_array().map(f32::to_bits);
            let next = ids.len() as u32;
            *ids.entry(key).or_insert(next)
        })
        .collect();
    let mut edges: Vec<u64> = Vec::with_capacity(3 * d.indices.len());
    for tri in &d.indices {
        let [a, b, c] = tri.map(|i| weld[i as usize]);
        if a == b || b == c || c == a {
            // A triangle with a repeated vertex has no area and bounds nothing.
            continue;
        }
        for (x, y) in [(a, b), (b, c), (c, a)] {
            edges.push(u64::from(x) << 32 | u64::from(y));
        }
    }
    if edges.is_empty() {
        return false;
    }
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0] == w[1]) {
        return false;
    }
    edges
        .iter()
        .all(|&e| edges.binary_search(&e.rotate_left(32)).is_ok())
}

/// A triangle crossing competing to be the reported hit.
struct Candidate {
    /// The triangle, in tree order.
    triangle: usize,
    hit: TriangleHit,
    /// Unit geometric normal.
    normal: Vec3,
    /// Whether the normal faces the ray (it enters there).
    front: bool,
    /// `|cos|` of the angle between the ray and the normal.
    cos: f32,
    /// Bound on the error of `hit.t`: rounding of the coordinates, relative to their
    /// magnitude, over the cosine (a grazing ray's crossing slides along the plane).
    error: f32,
}

impl Candidate {
    fn new(triangle: usize, hit: TriangleHit, corners: &[Vec3; 3], ray: &Ray, scale: f32) -> Self {
        let [p0, p1, p2] = *corners;
        // A triangle with collinear corners can pass the test through rounding but has no
        // normal; facing the ray is the only sensible answer.
        let normal = (p1 - p0).cross(p2 - p0).normalize_or(-ray.dir);
        let cos_signed = normal.dot(ray.dir);
        let cos = cos_signed.abs().max(1e-6);
        Self {
            triangle,
            hit,
            normal,
            front: cos_signed < 0.0,
            cos,
            error: TIE * (scale + hit.t) / cos,
        }
    }

    /// Whether the two crossings are equal within their error bounds.
    fn ties(&self, other: &Self) -> bool {
        (self.hit.t - other.hit.t).abs() <= self.error + other.error
    }

    /// Whether `self` is to be reported rather than `other`: nearer, or tied and facing the
    /// ray where `other` does not, or tied, facing alike and met more squarely.
    fn beats(&self, other: &Self) -> bool {
        if !self.ties(other) {
            return self.hit.t < other.hit.t;
        }
        if self.front != other.front {
            return self.front;
        }
        if self.cos != other.cos {
            return self.cos > other.cos;
        }
        self.hit.t < other.hit.t
    }
}

/// Where a ray meets a triangle.
#[derive(Clone, Copy, Debug)]
struct TriangleHit {
    t: f32,
    /// Weights of the three corners.
    barycentric: [f32; 3],
}

/// A ray prepared for the watertight test: its origin and the map into the frame where it runs
/// along +z with unit speed.
struct ShearedRay {
    origin: Vec3,
    /// The map with rows `e_kx - S_x e_kz`, `e_ky - S_y e_kz`, `S_z e_kz`, for the permutation
    /// that makes `kz` the direction's dominant axis.
    shear: Mat3A,
}

impl ShearedRay {
    fn new(ray: &Ray) -> Self {
        let d = ray.dir.to_array();
        let a = ray.dir.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        // Keep the winding of the permuted frame, so that edge functions keep their sign.
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / d[kz];
        let (sx, sy) = (d[kx] * sz, d[ky] * sz);
        // Columns of the map: world axis k goes to column k. Products with its exact 0 and 1
        // entries are exact, so each sheared coordinate is rounded once, as in the paper's
        // scalar form.
        let mut cols = [[0.0f32; 3]; 3];
        cols[kx][0] = 1.0;
        cols[ky][1] = 1.0;
        cols[kz] = [-sx, -sy, sz];
        Self {
            origin: ray.origin,
            shear: Mat3A::from_cols_array_2d(&cols),
        }
    }

    /// The hit with the triangle in `(0, t_max)`, if any; both sides count.
    #[inline(always)]
    fn intersect(&self, corners: &[Vec3; 3], t_max: f32) -> Option<TriangleHit> {
        let a = self.shear * (corners[0] - self.origin);
        let b = self.shear * (corners[1] - self.origin);
        let c = self.shear * (corners[2] - self.origin);
        let mut u = c.x * b.y - c.y * b.x;
        let mut v = a.x * c.y - a.y * c.x;
        let mut w = b.x * a.y - b.y * a.x;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            // On an edge to f32 precision: decide in f64, where the products are exact.
            let cross = |p: Vec3, q: Vec3| {
                (f64::from(p.x) * f64::from(q.y) - f64::from(p.y) * f64::from(q.x)) as f32
            };
            u = cross(c, b);
            v = cross(a, c);
            w = cross(b, a);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        // t = t_scaled / det must lie in (0, t_max); test before dividing.
        let t_scaled = u * a.z + v * b.z + w * c.z;
        if det < 0.0 {
            if t_scaled >= 0.0 || t_scaled <= t_max * det {
                return None;
            }
        } else if t_scaled <= 0.0 || t_scaled >= t_max * det {
            return None;
        }
        let inv = det.recip();
        let t = t_scaled * inv;
        (t > 0.0 && t < t_max).then_some(TriangleHit {
            t,
            barycentric: [u * inv, v * inv, w * inv],
        })
    }
}

/// Test meshes, shared by the shape suite and the tests of the scene's tree.
#[cfg(test)]
pub(crate) mod fixtures {
    use super::*;

    /// The unit cube `[-0.5, 0.5]^3` as 12 triangles wound outwards.
    pub fn cube(transform: &Transform) -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { -0.5 } else { 0.5 },
                    if i & 2 == 0 { -0.5 } else { 0.5 },
                    if i & 4 == 0 { -0.5 } else { 0.5 },
                )
            })
            .collect();
        // Each face as a quad (counter-clockwise seen from outside), split into two triangles.
        let quads = [
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 2, 3, 1], // -z
            [4, 5, 7, 6], // +z
        ];
        let indices = quads
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        Mesh::new(positions, None, indices, transform).unwrap()
    }

    /// An icosphere: the icosahedron with each face split `level` times into four, its
    /// vertices pushed onto the unit sphere (so that each position is also its smooth normal).
    /// Returns positions and triangles, wound outwards.
    pub fn icosphere(level: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let t = (1.0 + 5f32.sqrt()) / 2.0;
        let mut positions: Vec<Vec3> = [
            [-1.0, t, 0.0],
            [1.0, t, 0.0],
            [-1.0, -t, 0.0],
            [1.0, -t, 0.0],
            [0.0, -1.0, t],
            [0.0, 1.0, t],
            [0.0, -1.0, -t],
            [0.0, 1.0, -t],
            [t, 0.0, -1.0],
            [t, 0.0, 1.0],
            [-t, 0.0, -1.0],
            [-t, 0.0, 1.0],
        ]
        .iter()
        .map(|&p| Vec3::from(p).normalize())
        .collect();
        let mut faces: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..level {
            let mut midpoints = std::collections::HashMap::new();
            let mut mid = |a: u32, b: u32, positions: &mut Vec<Vec3>| {
                *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    let p = (positions[a as usize] + positions[b as usize]).normalize();
                    positions.push(p);
                    positions.len() as u32 - 1
                })
            };
            faces = faces
                .iter()
                .flat_map(|&[a, b, c]| {
                    let ab = mid(a, b, &mut positions);
                    let bc = mid(b, c, &mut positions);
                    let ca = mid(c, a, &mut positions);
                    [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
                })
                .collect();
        }
        (positions, faces)
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::{cube, icosphere};
    use super::*;

    fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
        Ray::new(Vec3::from(o), Vec3::from(d).normalize())
    }

    #[test]
    fn the_cube_is_hit_like_the_analytic_box() {
        let m = cube(&Transform::IDENTITY);
        let h = m.intersect(&ray([0.1, 0.2, 5.0], [0.0, 0.0, -1.0]), f32::INFINITY);
        let h = h.expect("hit");
        assert!((h.t - 4.5).abs() < 1e-6);
        assert_eq!(h.normal, Vec3::Z);
        assert_eq!(h.shading_normal, Vec3::Z);
        // From inside, out through +x.
        let h = m.intersect(&ray([0.0, 0.1, 0.0], [1.0, 0.0, 0.0]), f32::INFINITY);
        assert_eq!(h.expect("hit").normal, Vec3::X);
        assert!(
            m.intersect(&ray([0.0, 0.6, 5.0], [0.0, 0.0, -1.0]), 10.0)
                .is_none()
        );
        assert!(m.occluded(&ray([0.1, 0.2, 5.0], [0.0, 0.0, -1.0]), 10.0));
        assert!(!m.occluded(&ray([0.1, 0.2, 5.0], [0.0, 0.0, -1.0]), 4.0));
    }

    #[test]
    fn rays_through_shared_edges_and_vertices_never_slip_through() {
        // A flat grid of 2 x 2 quads at z = 0, each split into two triangles: rays straight
        // down through its vertices and the midpoints of its edges, including the diagonals.
        let mut positions = Vec::new();
        for y in 0..3 {
            for x in 0..3 {
                positions.push(Vec3::new(x as f32 * 0.7, y as f32 * 0.3, 0.0));
            }
        }
        let mut indices = Vec::new();
        for y in 0..2u32 {
            for x in 0..2u32 {
                let i = y * 3 + x;
                indices.push([i, i + 1, i + 4]);
                indices.push([i, i + 4, i + 3]);
            }
        }
        let m = Mesh::new(positions.clone(), None, indices, &Transform::IDENTITY).unwrap();
        let mut targets = positions.clone();
        for a in &positions {
            for b in &positions {
                targets.push((*a + *b) * 0.5);
            }
        }
        for p in targets {
            // Inside the grid's outline (the outer boundary may rightly go either way).
            if p.x <= 0.0 || p.x >= 1.4 || p.y <= 0.0 || p.y >= 0.6 {
                continue;
            }
            for d in [[0.0, 0.0, -1.0], [0.3, -0.2, -1.0], [-0.01, 0.02, 1.0]] {
                let d = Vec3::from(d).normalize();
                let r = Ray::new(p - d * 3.0, d);
                assert!(m.intersect(&r, f32::INFINITY).is_some(), "{r:?}");
            }
        }
    }

    #[test]
    fn mirrored_meshes_keep_outward_normals() {
        let t = Transform::from_srt(Vec3::new(-1.0, 1.0, 1.0), Vec3::ZERO, Vec3::ZERO).unwrap();
        let m = cube(&t);
        let h = m.intersect(&ray([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]), f32::INFINITY);
        assert_eq!(h.unwrap().normal, Vec3::Z);
        let h = m.intersect(&ray([5.0, 0.0, 0.0], [-1.0, 0.0, 0.0]), f32::INFINITY);
        assert_eq!(h.unwrap().normal, Vec3::X);
        assert!(m.is_closed());
    }

    #[test]
    fn vertex_normals_are_interpolated_and_face_the_geometric_side() {
        let (positions, faces) = icosphere(2);
        let normals = positions.clone();
        let t = Transform::from_srt(Vec3::new(2.0, 1.0, 1.0), Vec3::ZERO, Vec3::ZERO).unwrap();
        let m = Mesh::new(positions, Some(normals), faces, &t).unwrap();
        for i in 0..200 {
            let mut rng = crate::sampling::Rng::for_item(1, 0, i);
            let d = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
            let h = m
                .intersect(&Ray::new(Vec3::ZERO, d), f32::INFINITY)
                .unwrap();
            assert!((h.shading_normal.length() - 1.0).abs() < 1e-5);
            assert!(h.shading_normal.dot(h.normal) > 0.0);
            // The ellipsoid x²/4 + y² + z² = 1 has its normal along (x/4, y, z).
            let p = h.point;
            let exact = Vec3::new(p.x / 4.0, p.y, p.z).normalize();
            assert!(h.shading_normal.dot(exact) > 0.99, "{h:?}");
        }
        // Normals given the wrong way round are turned to the geometric side.
        let (positions, faces) = icosphere(1);
        let inward: Vec<Vec3> = positions.iter().map(|p| -*p).collect();
        let m = Mesh::new(positions, Some(inward), faces, &Transform::IDENTITY).unwrap();
        let h = m.intersect(&ray([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]), f32::INFINITY);
        let h = h.unwrap();
        assert!(h.normal.z > 0.9 && h.shading_normal.z > 0.9, "{h:?}");
    }

    #[test]
    fn computed_normals_weigh_triangles_by_their_angle() {
        // The corner of a cube cut into one triangle per face: each face meets the corner
        // vertex at a right angle, so its normal is the diagonal whatever the triangles'
        // sizes.
        let positions = vec![
            Vec3::ZERO,
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 0.2),
        ];
        let indices = vec![[0, 2, 1], [0, 3, 2], [0, 1, 3]];
        let n = angle_weighted_normals(&positions, &indices);
        let diagonal = -Vec3::ONE.normalize();
        assert!((n[0] - diagonal).length() < 1e-6, "{:?}", n[0]);
        // A fan of two slivers and a wide triangle around a vertex weigh what their angles do:
        // splitting a triangle at the vertex changes nothing.
        let fan = vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0).normalize(),
            Vec3::Y,
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let whole = angle_weighted_normals(&fan, &[[0, 1, 3], [0, 4, 1]]);
        let split = angle_weighted_normals(&fan, &[[0, 1, 2], [0, 2, 3], [0, 4, 1]]);
        assert!((whole[0] - split[0]).length() < 1e-6);
        // Each face at a right angle: (0, 0, 1) and (0, 1, 0) weigh π/2 each.
        assert!((whole[0] - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6);
        // A degenerate triangle adds nothing, and a vertex only it touches gets no normal.
        let n = angle_weighted_normals(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0], &[[0, 1, 2]]);
        assert_eq!(n, vec![Vec3::ZERO; 3]);
    }

    #[test]
    fn closedness_is_detected() {
        assert!(cube(&Transform::IDENTITY).is_closed());
        let (p, f) = icosphere(2);
        assert!(
            Mesh::new(p.clone(), None, f.clone(), &Transform::IDENTITY)
                .unwrap()
                .is_closed()
        );
        // One triangle missing: open.
        let open = Mesh::new(p.clone(), None, f[1..].to_vec(), &Transform::IDENTITY).unwrap();
        assert!(!open.is_closed());
        // One triangle flipped: inconsistent.
        let mut flipped = f.clone();
        flipped[0].swap(1, 2);
        assert!(
            !Mesh::new(p.clone(), None, flipped, &Transform::IDENTITY)
                .unwrap()
                .is_closed()
        );
        // Seams: every triangle with its own copy of its vertices is still closed.
        let positions: Vec<Vec3> = f.iter().flat_map(|t| t.map(|i| p[i as usize])).collect();
        let indices = (0..f.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect();
        assert!(
            Mesh::new(positions, None, indices, &Transform::IDENTITY)
                .unwrap()
                .is_closed()
        );
    }

    #[test]
    fn bad_input_is_rejected() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let id = &Transform::IDENTITY;
        assert!(matches!(
            Mesh::new(p.clone(), None, vec![], id),
            Err(MeshError::Empty)
        ));
        assert!(matches!(
            Mesh::new(p.clone(), None, vec![[0, 1, 3]], id),
            Err(MeshError::IndexOutOfRange {
                triangle: 0,
                index: 3,
                vertices: 3
            })
        ));
        assert!(matches!(
            Mesh::new(p.clone(), Some(vec![Vec3::Z]), vec![[0, 1, 2]], id),
            Err(MeshError::NormalCount { .. })
        ));
        let nan = vec![Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)];
        assert!(matches!(
            Mesh::new(nan, None, vec![[0, 1, 2]], id),
            Err(MeshError::NonFinite { index: 2, .. })
        ));
        let e = Mesh::new(p, None, vec![[0, 1, 7]], id).unwrap_err();
        assert_eq!(
            e.to_string(),
            "triangle 0 refers to vertex 7, but there are only 3 vertices"
        );
    }

    #[test]
    fn attributes_are_checked() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let id = &Transform::IDENTITY;
        let with = |a: Attribute| {
            Mesh::with_attributes(p.clone(), None, None, vec![[0, 1, 2]], vec![a], id)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        let v = AttributeKind::Vertex;
        assert_eq!(with(Attribute::new("vertex_w", v, 1, vec![1.0; 3])), Ok(()));
        let errors = [
            (
                Attribute::new("w", v, 1, vec![1.0; 3]),
                "must begin with `vertex_`",
            ),
            (
                Attribute::new("face_w", v, 1, vec![1.0; 3]),
                "must begin with `vertex_`",
            ),
            (Attribute::new("vertex_w", v, 2, vec![1.0; 6]), "2 channels"),
            (
                Attribute::new("vertex_w", v, 3, vec![1.0; 3]),
                "3 values for 3 vertices",
            ),
            (
                Attribute::new("face_w", AttributeKind::Face, 1, vec![1.0; 3]),
                "3 values for 1 triangles",
            ),
            (
                Attribute::new("vertex_w", v, 1, vec![1.0, f32::NAN, 0.0]),
                "vertex 1 has a non-finite value",
            ),
        ];
        for (a, want) in errors {
            let e = with(a).unwrap_err();
            assert!(e.contains(want), "expected `{want}` in {e}");
        }
        let twice = vec![Attribute::new("vertex_w", v, 1, vec![1.0; 3]); 2];
        let e = Mesh::with_attributes(p, None, None, vec![[0, 1, 2]], twice, id).unwrap_err();
        assert_eq!(e.to_string(), "attribute `vertex_w`: given twice");
    }

    #[test]
    fn attributes_follow_triangles_through_the_tree_and_mirroring() {
        // A row of triangles, each with its face index as its face value and its vertices'
        // x as a vertex value, under a mirroring transform (which swaps corners 1 and 2).
        let n = 40;
        let mut positions = Vec::new();
        let mut indices = Vec::new();
        for k in 0..n {
            let x = 2.0 * k as f32;
            let base = positions.len() as u32;
            positions.extend([
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(x + 1.0, 0.0, 0.0),
                Vec3::new(x, 1.0, 0.0),
            ]);
            indices.push([base, base + 1, base + 2]);
        }
        let xs: Vec<f32> = positions.iter().map(|p| p.x).collect();
        let faces: Vec<f32> = (0..n).map(|k| k as f32).collect();
        let attributes = vec![
            Attribute::new("vertex_x", AttributeKind::Vertex, 1, xs),
            Attribute::new("face_k", AttributeKind::Face, 1, faces),
        ];
        let mirror =
            Transform::from_srt(Vec3::new(-1.0, 1.0, 1.0), Vec3::ZERO, Vec3::ZERO).unwrap();
        let m = Mesh::with_attributes(positions, None, None, indices, attributes, &mirror).unwrap();
        let (vx, fk) = (
            m.attribute_index("vertex_x").unwrap(),
            m.attribute_index("face_k").unwrap(),
        );
        for k in 0..n {
            // The input point (x, 0.5) of triangle k, mirrored to (-x, 0.5).
            let x = 2.0 * k as f32 + 0.25;
            let ray = Ray::new(Vec3::new(-x, 0.5, 1.0), -Vec3::Z);
            let hit = m.intersect(&ray, f32::INFINITY).unwrap();
            assert_eq!(m.eval_attribute(fk, &hit.prim), [k as f32; 3]);
            let got = m.eval_attribute(vx, &hit.prim)[0];
            assert!((got - x).abs() < 1e-4, "triangle {k}: {got} for {x}");
        }
    }

    #[test]
    fn clones_share_and_compare_equal() {
        let m = cube(&Transform::IDENTITY);
        let c = m.clone();
        assert!(Arc::ptr_eq(&m.data, &c.data));
        assert_eq!(m, c);
        assert_eq!(m, cube(&Transform::IDENTITY));
        let moved = Transform::from_srt(Vec3::ONE, Vec3::ZERO, Vec3::X).unwrap();
        assert_ne!(m, cube(&moved));
        assert!(format!("{m:?}").contains("triangles: 12"));
    }
}
