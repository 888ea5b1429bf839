//! Reading triangle meshes: Wavefront OBJ (through `tobj`) and PLY, ASCII or binary of either
//! byte order (through `ply-rs-bw`).
//!
//! Both readers return a [`Mesh`] placed by the transform they are given. Every error names the
//! file and what is wrong with it, with the line where the format is text and the line is known.

pub mod serialized;

use crate::geometry::shape::{Attribute, AttributeKind, Mesh, MeshError};
use crate::geometry::{Transform, Vec2, Vec3};
use crate::io::grouped;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{Encoding, Header, Property, PropertyAccess, PropertyType, ScalarType};
use std::path::Path;

/// Largest mesh file, in bytes: 4 GiB, about 150 million triangles of binary PLY.
pub const MAX_MESH_FILE_BYTES: u64 = 4 << 30;
/// Most vertices in one mesh file. Each costs 12 bytes (24 with normals) in memory.
pub const MAX_MESH_VERTICES: usize = 100_000_000;
/// Most triangles in one mesh file (after polygons are split into triangles). Each costs about
/// 80 bytes with its share of the mesh's BVH.
pub const MAX_MESH_TRIANGLES: usize = 100_000_000;
/// Most named attributes (vertex and face ones together) one PLY file may give; each costs 4
/// or 12 bytes a vertex or face.
pub const MAX_MESH_ATTRIBUTES: usize = 16;

/// How to read an OBJ file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjOptions {
    /// Whether to turn texture coordinates upside down, `v ↦ 1 - v` (Mitsuba's
    /// `flip_tex_coords`, default true): OBJ files put `v = 0` at the bottom of the image, the
    /// bitmap textures at the top.
    pub flip_tex_coords: bool,
}

impl Default for ObjOptions {
    fn default() -> Self {
        Self {
            flip_tex_coords: true,
        }
    }
}

/// Reads a Wavefront OBJ file with the default [`ObjOptions`] (Mitsuba's).
pub fn load_obj(path: &Path, transform: &Transform) -> Result<Mesh, MeshError> {
    load_obj_with(path, transform, &ObjOptions::default())
}

/// Reads a Wavefront OBJ file: every object and group in it becomes part of one mesh, polygons
/// are split into triangles, and vertex normals (`vn`) and texture coordinates (`vt`) are each
/// used if every face has them (a mesh has them everywhere or nowhere). Materials are ignored.
pub fn load_obj_with(
    path: &Path,
    transform: &Transform,
    obj: &ObjOptions,
) -> Result<Mesh, MeshError> {
    parse_obj_with(&read(path)?, path, transform, obj)
}

/// [`load_obj`] of the bytes of a file; `path` names it in errors.
pub fn parse_obj(text: &[u8], path: &Path, transform: &Transform) -> Result<Mesh, MeshError> {
    parse_obj_with(text, path, transform, &ObjOptions::default())
}

/// [`load_obj_with`] of the bytes of a file; `path` names it in errors.
pub fn parse_obj_with(
    text: &[u8],
    path: &Path,
    transform: &Transform,
    obj: &ObjOptions,
) -> Result<Mesh, MeshError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    // Face indices are checked first, by a scan of our own: `tobj` computes offsets from
    // them without overflow checks (found by fuzzing, `fuzz/regressions/obj/`). The scan needs
    // the text, so a file that is not UTF-8 is refused here, at the line of its first bad byte:
    // `tobj` would refuse it too, but only on reaching that line, after exporting the groups
    // before it with their faces unchecked (found by fuzzing too).
    let utf8 = std::str::from_utf8(text).map_err(|e| MeshError::Parse {
        path: path.to_path_buf(),
        line: Some(
            1 + text[..e.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count(),
        ),
        message: "not a valid OBJ file: not UTF-8 text".into(),
    })?;
    if let Some(line) = locate_obj_error(utf8, &tobj::LoadError::FaceVertexOutOfBounds) {
        return Err(MeshError::Parse {
            path: path.to_path_buf(),
            line: Some(line),
            message: "not a valid OBJ file: a face has fewer than 3 corners or refers to a \
                      vertex, texture coordinate or normal that does not exist"
                .into(),
        });
    }
    // Materials are not ours to read: `mtllib` lines are skipped.
    let (models, _) = tobj::load_obj_buf(&mut &text[..], &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| MeshError::Parse {
        path: path.to_path_buf(),
        line: locate_obj_error(utf8, &e),
        message: format!("not a valid OBJ file: {e}"),
    })?;
    let with_normals = models
        .iter()
        .all(|m| m.mesh.indices.is_empty() || !m.mesh.normals.is_empty());
    let with_uvs = models.iter().all(|m| {
        m.mesh.indices.is_empty() || m.mesh.texcoords.len() / 2 == m.mesh.positions.len() / 3
    });
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let mut indices = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = positions.len() as u32;
        positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        if with_normals {
            normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0], n[1], n[2])),
            );
        }
        if with_uvs {
            uvs.extend(m.texcoords.chunks_exact(2).map(|t| {
                let v = if obj.flip_tex_coords {
                    1.0 - t[1]
                } else {
                    t[1]
                };
                Vec2::new(t[0], v)
            }));
        }
        indices.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    let limit = |what: &str, count: usize, max: usize, keyword: &str| {
        (count > max).then(|| MeshError::Parse {
            path: path.to_path_buf(),
            line: nth_statement_line(text, keyword, max + 1),
            message: format!(
                "{count} {what}: a mesh may have at most {} (the limit of the format)",
                grouped(max)
            ),
        })
    };
    if let Some(e) = limit("vertices", positions.len(), MAX_MESH_VERTICES, "v")
        .or_else(|| limit("triangles", indices.len(), MAX_MESH_TRIANGLES, "f"))
    {
        return Err(e);
    }
    let normals = (with_normals && !normals.is_empty()).then_some(normals);
    let uvs = (with_uvs && !uvs.is_empty()).then_some(uvs);
    Mesh::with_uvs(positions, normals, uvs, indices, transform)
        .map(|m| m.with_source(path))
        .map_err(|e| in_file(path, e))
}

/// The 1-based line of the `n`-th (1-based) OBJ statement starting with `keyword`, where a
/// count limit is crossed (for triangles, the polygon that crosses it is near enough).
fn nth_statement_line(text: &[u8], keyword: &str, n: usize) -> Option<usize> {
    text.split(|&b| b == b'\n')
        .enumerate()
        .filter(|(_, line)| {
            let line = line.trim_ascii_start();
            line.starts_with(keyword.as_bytes())
                && line.get(keyword.len()).is_some_and(u8::is_ascii_whitespace)
        })
        .nth(n.saturating_sub(1))
        .map(|(i, _)| i + 1)
}

/// Reads a PLY file, ASCII or binary (little- or big-endian): the `vertex` element's `x y z`
/// (any numeric type), if all three are present `nx ny nz`, and texture coordinates under
/// any of the names Mitsuba reads (`u v`, `s t`, `texture_u texture_v`); the `face` element's
/// `vertex_indices` (or `vertex_index`) lists of any integer type, polygons split into
/// triangle fans. Other elements and properties are skipped.
pub fn load_ply(path: &Path, transform: &Transform) -> Result<Mesh, MeshError> {
    parse_ply(&read(path)?, path, transform)
}

/// [`load_ply`] of the bytes of a file; `path` names it in errors.
pub fn parse_ply(bytes: &[u8], path: &Path, transform: &Transform) -> Result<Mesh, MeshError> {
    let parse_error = |line: Option<usize>, message: String| MeshError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut reader = std::io::Cursor::new(bytes);
    let header = Parser::<Vertex>::new()
        .read_header(&mut reader)
        .map_err(|e| {
            let (line, message) = split_line(&e.to_string());
            parse_error(line, format!("not a valid PLY header: {message}"))
        })?;
    let layout = Layout::of(&header).map_err(|m| parse_error(None, m))?;
    let ascii = header.encoding == Encoding::Ascii;
    let header_end = reader.position() as usize;
    let header_lines = bytes[..header_end].iter().filter(|&&b| b == b'\n').count();
    check_element_counts(&header, &bytes[..header_end], bytes.len() - header_end)
        .map_err(|(line, message)| parse_error(line, message))?;

    // Elements follow one another in header order, one line each in ASCII.
    let mut first_line = header_lines + 1;
    let (mut vertices, mut faces, mut face_line) = (Vec::new(), Vec::new(), 0);
    for element in header.elements.values() {
        let payload_error = |e: std::io::Error| {
            let (line, message) = split_line(&e.to_string());
            let line = line.filter(|_| ascii).map(|l| first_line + l);
            parse_error(
                line,
                format!("in element `{}`: {}", element.name, message.trim()),
            )
        };
        match element.name.as_str() {
            "vertex" => {
                vertices = Parser::<Vertex>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(payload_error)?;
            }
            "face" => {
                face_line = first_line;
                faces = Parser::<Face>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(payload_error)?;
            }
            _ => {
                Parser::<Skipped>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(payload_error)?;
            }
        }
        first_line += element.count;
    }

    let line_of_face = |k: usize| ascii.then_some(face_line + k);
    let mut indices = Vec::with_capacity(faces.len());
    for (k, face) in faces.iter().enumerate() {
        if face.indices.len() < 3 {
            return Err(parse_error(
                line_of_face(k),
                format!(
                    "face {k} has {} vertices; a face needs at least 3",
                    face.indices.len()
                ),
            ));
        }
        let corner = |i: i64| {
            u32::try_from(i)
                .ok()
                .filter(|&i| (i as usize) < vertices.len())
                .ok_or_else(|| {
                    parse_error(
                        line_of_face(k),
                        format!(
                            "face {k} refers to vertex {i}, but there are only {} vertices",
                            vertices.len()
                        ),
                    )
                })
        };
        let first = corner(face.indices[0])?;
        for pair in face.indices[1..].windows(2) {
            indices.push([first, corner(pair[0])?, corner(pair[1])?]);
        }
        if indices.len() > MAX_MESH_TRIANGLES {
            return Err(parse_error(
                line_of_face(k),
                format!(
                    "more than {} triangles: a mesh may have at most that many (the limit of \
                     the format)",
                    grouped(MAX_MESH_TRIANGLES)
                ),
            ));
        }
    }
    let mut attributes = Vec::new();
    for spec in &layout.vertex_attributes {
        attributes.push(spec.gather(AttributeKind::Vertex, vertices.iter().map(|v| &v.extra)));
    }
    for spec in &layout.face_attributes {
        // Each triangle of a polygon's fan carries the polygon's value.
        let per_triangle = faces
            .iter()
            .flat_map(|f| std::iter::repeat_n(&f.extra, f.indices.len().saturating_sub(2)));
        attributes.push(spec.gather(AttributeKind::Face, per_triangle));
    }
    let positions = vertices.iter().map(|v| v.position).collect();
    let normals = layout
        .normals
        .then(|| vertices.iter().map(|v| v.normal).collect());
    let uvs = layout.uvs.then(|| vertices.iter().map(|v| v.uv).collect());
    Mesh::with_attributes(positions, normals, uvs, indices, attributes, transform)
        .map(|m| m.with_source(path))
        .map_err(|e| in_file(path, e))
}

/// The whole file, or an error naming it; files over [`MAX_MESH_FILE_BYTES`] are refused unread.
fn read(path: &Path) -> Result<Vec<u8>, MeshError> {
    super::read_limited(path, MAX_MESH_FILE_BYTES).map_err(|e| match e {
        super::ReadLimitedError::Io(source) => MeshError::Io {
            path: path.to_path_buf(),
            source,
        },
        too_large => MeshError::Parse {
            path: path.to_path_buf(),
            line: None,
            message: too_large.to_string(),
        },
    })
}

/// Checks the header's element counts before any payload is read: the vertex count against
/// [`MAX_MESH_VERTICES`], the face count against [`MAX_MESH_TRIANGLES`], and every count
/// against the bytes left in the file (each element takes at least a byte a property, two in
/// ASCII), so that a header claiming billions of entries is refused at once rather than read
/// until the file ends. Errors carry the header line of the element.
fn check_element_counts(
    header: &Header,
    header_bytes: &[u8],
    payload_bytes: usize,
) -> Result<(), (Option<usize>, String)> {
    let line_of = |name: &str| {
        String::from_utf8_lossy(header_bytes)
            .lines()
            .position(|l| {
                let mut words = l.split_whitespace();
                words.next() == Some("element") && words.next() == Some(name)
            })
            .map(|i| i + 1)
    };
    let ascii = header.encoding == Encoding::Ascii;
    for element in header.elements.values() {
        let limit = match element.name.as_str() {
            "vertex" => Some((MAX_MESH_VERTICES, "vertices")),
            "face" => Some((MAX_MESH_TRIANGLES, "faces")),
            _ => None,
        };
        if let Some((max, what)) = limit
            && element.count > max
        {
            return Err((
                line_of(&element.name),
                format!(
                    "{} {what}: a mesh may have at most {} (the limit of the format)",
                    element.count,
                    grouped(max)
                ),
            ));
        }
        let least: usize = element
            .properties
            .values()
            .map(|p| match (&p.data_type, ascii) {
                (_, true) => 2,
                (PropertyType::Scalar(s), false) => scalar_bytes(s),
                (PropertyType::List(count, _), false) => scalar_bytes(count),
            })
            .sum::<usize>()
            .max(1);
        if element.count.saturating_mul(least) > payload_bytes {
            return Err((
                line_of(&element.name),
                format!(
                    "element `{}` has {} entries of at least {least} bytes each, but only \
                     {payload_bytes} bytes follow the header",
                    element.name, element.count
                ),
            ));
        }
    }
    Ok(())
}

/// Bytes of one binary scalar.
fn scalar_bytes(s: &ScalarType) -> usize {
    match s {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// A data error of a mesh read from `path`.
fn in_file(path: &Path, e: MeshError) -> MeshError {
    MeshError::InFile {
        path: path.to_path_buf(),
        source: Box::new(e),
    }
}

/// Splits `ply-rs-bw`'s `Line N: message` into the number and the message, and drops its
/// quoting of the offending text after the first line.
fn split_line(message: &str) -> (Option<usize>, String) {
    let first = message.lines().next().unwrap_or(message);
    let detail = message
        .lines()
        .find_map(|l| l.trim().strip_prefix("Error:"))
        .map(|d| format!(" ({})", d.trim()))
        .unwrap_or_default();
    match first
        .strip_prefix("Line ")
        .and_then(|rest| rest.split_once(':'))
        .and_then(|(n, rest)| Some((n.trim().parse().ok()?, rest)))
    {
        Some((n, rest)) => (Some(n), format!("{}{detail}", rest.trim())),
        None => (None, format!("{}{detail}", first.trim())),
    }
}

/// What a PLY header provides, checked before any data are read.
struct Layout {
    normals: bool,
    uvs: bool,
    /// The vertex element's attributes.
    vertex_attributes: Vec<AttributeSpec>,
    /// The face element's attributes.
    face_attributes: Vec<AttributeSpec>,
}

/// A mesh attribute read from PLY properties: its name and, for each channel, the position of
/// its property among the element's [`extra`](Vertex::extra) values and the property's type.
#[derive(Debug, PartialEq)]
struct AttributeSpec {
    name: String,
    fields: Vec<(usize, ScalarType)>,
}

impl AttributeSpec {
    /// The attribute's values from each element's extra values. Integer properties are
    /// normalised to [0, 1] (by the type's largest value) and decoded from sRGB, as Mitsuba's
    /// PLY reader declares them (`Normalized | Gamma`); floating-point ones are taken as they
    /// are (linear).
    fn gather<'a>(
        &self,
        kind: AttributeKind,
        extras: impl Iterator<Item = &'a Vec<f32>>,
    ) -> Attribute {
        let values = extras
            .flat_map(|extra| {
                self.fields
                    .iter()
                    .map(move |(i, ty)| decode(extra.get(*i).copied().unwrap_or(0.0), ty))
            })
            .collect();
        Attribute::new(self.name.clone(), kind, self.fields.len(), values)
    }
}

/// A PLY attribute value as Mitsuba reads it: an integer type's value normalised by the
/// type's largest value and decoded from sRGB, a float as it is.
fn decode(v: f32, ty: &ScalarType) -> f32 {
    let max = match ty {
        ScalarType::Float | ScalarType::Double => return v,
        ScalarType::Char => i8::MAX as f32,
        ScalarType::UChar => u8::MAX as f32,
        ScalarType::Short => i16::MAX as f32,
        ScalarType::UShort => u16::MAX as f32,
        ScalarType::Int => i32::MAX as f32,
        ScalarType::UInt => u32::MAX as f32,
    };
    let n = (v / max).max(-1.0);
    crate::texture::srgb_to_linear(n.abs()).copysign(n)
}

/// Vertex properties the mesh itself uses (the rest may be attributes).
fn reserved_vertex_property(name: &str) -> bool {
    matches!(name, "x" | "y" | "z" | "nx" | "ny" | "nz")
        || UV_NAMES.iter().any(|&(u, v)| name == u || name == v)
}

/// Face properties the mesh itself uses.
fn reserved_face_property(name: &str) -> bool {
    matches!(name, "vertex_indices" | "vertex_index")
}

/// The last `_x` of a property name: its stem and its one-letter postfix.
fn split_postfix(name: &str) -> Option<(&str, char)> {
    let (stem, post) = name.rsplit_once('_')?;
    let mut chars = post.chars();
    let c = chars.next()?;
    chars.next().is_none().then_some((stem, c))
}

/// The postfix sequences of multi-channel attributes (Mitsuba's): `x y z w`, `r g b a`,
/// `0 1 2 3`, `1 2 3 4`, one column each.
const POSTFIXES: [[char; 4]; 4] = [
    ['x', 'r', '0', '1'],
    ['y', 'g', '1', '2'],
    ['z', 'b', '2', '3'],
    ['w', 'a', '3', '4'],
];

/// The attributes of one element (`kind`) from its non-reserved scalar properties, `props`
/// (name and type, in header order: the order of the element's extra values), named as
/// Mitsuba 3's PLY reader names them:
///
/// - `r g b` (or `red green blue`) are `{vertex|face}_color`; an alpha channel (`a`, `alpha`)
///   is not read (Mitsuba makes a four-channel attribute of it, which none of its lookups can
///   evaluate);
/// - consecutive `{stem}_x {stem}_y {stem}_z` (or `_0 _1 _2`, `_1 _2 _3`) are `{prefix}{stem}`,
///   and `{stem}_r {stem}_g {stem}_b` are `{prefix}{stem}_color`; a lone `{stem}_x` (`_r`,
///   `_0`, `_1`) is a one-channel `{prefix}{stem}`; other runs (2 or 4 channels) are skipped,
///   as are properties without a one-letter postfix;
/// - a property already named with the element's prefix (`vertex_color_r`, `face_weight`, as
///   Mitsuba's own `write_ply` names attributes) keeps its name: `vertex_color_r _g _b` is
///   `vertex_color`, `face_weight` a one-channel `face_weight`. Mitsuba 3.9.1 prefixes these
///   once more (`vertex_vertex_color_color`) or skips them (`face_weight`), so that its own
///   files do not read back; caustic reads them back.
fn attribute_specs(kind: AttributeKind, props: &[(&str, ScalarType)]) -> Vec<AttributeSpec> {
    let prefix = kind.prefix();
    let mut specs: Vec<AttributeSpec> = Vec::new();
    let position = |n: &str| props.iter().position(|p| p.0 == n);
    let mut colour_names: &[&str] = &["r", "g", "b", "a"];
    let rgb = ["r", "g", "b"].map(position);
    let rgb = if rgb.iter().all(Option::is_some) {
        Some(rgb)
    } else {
        let long = ["red", "green", "blue"].map(position);
        long.iter().all(Option::is_some).then(|| {
            colour_names = &["r", "g", "b", "a", "red", "green", "blue", "alpha"];
            long
        })
    };
    if let Some(rgb) = rgb {
        specs.push(AttributeSpec {
            name: format!("{prefix}color"),
            fields: rgb
                .map(|i| {
                    let i = i.unwrap_or_default();
                    (i, props[i].1.clone())
                })
                .to_vec(),
        });
    }
    let mut stems: Vec<&str> = Vec::new();
    let push = |specs: &mut Vec<AttributeSpec>, name: String, fields: Vec<(usize, ScalarType)>| {
        if !specs.iter().any(|s| s.name == name) {
            specs.push(AttributeSpec { name, fields });
        }
    };
    // The run of `stem_<postfix>` properties from `i` in category `cat`: its length (≤ 4).
    let run = |i: usize, stem: &str, cat: usize| {
        let mut n = 1;
        while n < 4
            && i + n < props.len()
            && split_postfix(props[i + n].0) == Some((stem, POSTFIXES[n][cat]))
        {
            n += 1;
        }
        n
    };
    let mut i = 0;
    while i < props.len() {
        let (name, _) = props[i];
        if colour_names.contains(&name) {
            i += 1;
            continue;
        }
        let split = split_postfix(name);
        let cat = split.and_then(|(_, c)| POSTFIXES[0].iter().position(|&p| p == c));
        let field = |k: usize| (i + k, props[i + k].1.clone());
        if name.starts_with(prefix) {
            match (split, cat) {
                (Some((stem, _)), Some(cat)) if run(i, stem, cat) == 3 => {
                    push(&mut specs, stem.to_string(), (0..3).map(field).collect());
                    i += 3;
                }
                _ => {
                    push(&mut specs, name.to_string(), vec![field(0)]);
                    i += 1;
                }
            }
            continue;
        }
        let (Some((stem, _)), Some(cat)) = (split, cat) else {
            i += 1;
            continue;
        };
        let n = run(i, stem, cat);
        if (n == 1 || n == 3) && !stems.contains(&stem) {
            let colour = if cat == 1 { "_color" } else { "" };
            push(
                &mut specs,
                format!("{prefix}{stem}{colour}"),
                (0..n).map(field).collect(),
            );
        }
        stems.push(stem);
        i += n;
    }
    specs
}

/// The non-reserved scalar properties of `element` (name and type, in header order).
fn extra_properties(
    element: &ply_rs_bw::ply::ElementDef,
    reserved: fn(&str) -> bool,
) -> Vec<(&str, ScalarType)> {
    element
        .properties
        .values()
        .filter_map(|p| match &p.data_type {
            PropertyType::Scalar(s) if !reserved(&p.name) => Some((p.name.as_str(), s.clone())),
            _ => None,
        })
        .collect()
}

/// The pairs of vertex properties that hold texture coordinates, as Mitsuba names them.
const UV_NAMES: [(&str, &str); 3] = [("u", "v"), ("s", "t"), ("texture_u", "texture_v")];

impl Layout {
    fn of(header: &Header) -> Result<Self, String> {
        let vertex = header
            .elements
            .get("vertex")
            .ok_or("no `vertex` element in the header")?;
        let scalar = |name: &str| match vertex.properties.get(name).map(|p| &p.data_type) {
            Some(PropertyType::Scalar(_)) => Ok(true),
            Some(PropertyType::List(..)) => Err(format!(
                "vertex property `{name}` is a list; it must be a number"
            )),
            None => Ok(false),
        };
        for axis in ["x", "y", "z"] {
            if !scalar(axis)? {
                return Err(format!("the `vertex` element has no `{axis}` property"));
            }
        }
        let normal = ["nx", "ny", "nz"]
            .iter()
            .map(|n| scalar(n))
            .collect::<Result<Vec<bool>, String>>()?;
        let mut uvs = false;
        for (u, v) in UV_NAMES {
            uvs |= scalar(u)? && scalar(v)?;
        }
        let face = header
            .elements
            .get("face")
            .ok_or("no `face` element in the header")?;
        let list = ["vertex_indices", "vertex_index"]
            .iter()
            .find_map(|n| face.properties.get(*n))
            .ok_or("the `face` element has no `vertex_indices` (or `vertex_index`) property")?;
        match list.data_type {
            PropertyType::List(_, ScalarType::Float | ScalarType::Double) => Err(format!(
                "face property `{}` holds floating-point numbers; vertex indices must be integers",
                list.name
            )),
            PropertyType::List(..) => {
                let vertex_attributes = attribute_specs(
                    AttributeKind::Vertex,
                    &extra_properties(vertex, reserved_vertex_property),
                );
                let face_attributes = attribute_specs(
                    AttributeKind::Face,
                    &extra_properties(face, reserved_face_property),
                );
                let count = vertex_attributes.len() + face_attributes.len();
                if count > MAX_MESH_ATTRIBUTES {
                    return Err(format!(
                        "{count} vertex and face attributes: a mesh may have at most \
                         {MAX_MESH_ATTRIBUTES}"
                    ));
                }
                Ok(Self {
                    normals: normal.iter().all(|&n| n),
                    uvs,
                    vertex_attributes,
                    face_attributes,
                })
            }
            PropertyType::Scalar(_) => Err(format!(
                "face property `{}` is a single number; it must be a list of vertex indices",
                list.name
            )),
        }
    }
}

/// A scalar property as a number.
fn number(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v.into(),
        Property::UChar(v) => v.into(),
        Property::Short(v) => v.into(),
        Property::UShort(v) => v.into(),
        Property::Int(v) => v.into(),
        Property::UInt(v) => v.into(),
        Property::Float(v) => v.into(),
        Property::Double(v) => v,
        _ => return None,
    })
}

/// An integer list property as `i64`s.
fn integers(p: Property) -> Option<Vec<i64>> {
    fn widen<T: Into<i64>>(v: Vec<T>) -> Vec<i64> {
        v.into_iter().map(Into::into).collect()
    }
    Some(match p {
        Property::ListChar(v) => widen(v),
        Property::ListUChar(v) => widen(v),
        Property::ListShort(v) => widen(v),
        Property::ListUShort(v) => widen(v),
        Property::ListInt(v) => widen(v),
        Property::ListUInt(v) => widen(v),
        _ => return None,
    })
}

/// The part of a PLY vertex the renderer uses.
struct Vertex {
    position: Vec3,
    normal: Vec3,
    uv: Vec2,
    /// The values of the other scalar properties, in header order (attributes' channels;
    /// empty, unallocated, for a file without such properties).
    extra: Vec<f32>,
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Self {
            position: Vec3::ZERO,
            normal: Vec3::ZERO,
            uv: Vec2::ZERO,
            extra: Vec::new(),
        }
    }

    fn set_property(&mut self, name: &str, property: Property) {
        if !reserved_vertex_property(name) {
            if let Some(v) = number(&property) {
                self.extra.push(v as f32);
            }
            return;
        }
        if let Some(axis) = UV_NAMES
            .iter()
            .find_map(|&(u, v)| (name == u).then_some(0).or((name == v).then_some(1)))
        {
            // The header check made these scalars where they count.
            if let Some(value) = number(&property) {
                self.uv[axis] = value as f32;
            }
            return;
        }
        let (target, axis) = match name {
            "x" => (&mut self.position, 0),
            "y" => (&mut self.position, 1),
            "z" => (&mut self.position, 2),
            "nx" => (&mut self.normal, 0),
            "ny" => (&mut self.normal, 1),
            "nz" => (&mut self.normal, 2),
            _ => return,
        };
        // The header check made these scalars.
        if let Some(v) = number(&property) {
            target[axis] = v as f32;
        }
    }
}

/// A PLY face: its vertex indices and the values of its other scalar properties (in header
/// order).
struct Face {
    indices: Vec<i64>,
    extra: Vec<f32>,
}

impl PropertyAccess for Face {
    fn new() -> Self {
        Self {
            indices: Vec::new(),
            extra: Vec::new(),
        }
    }

    fn set_property(&mut self, name: &str, property: Property) {
        if reserved_face_property(name) {
            // The header check made this an integer list.
            if let Some(v) = integers(property) {
                self.indices = v;
            }
        } else if let Some(v) = number(&property) {
            self.extra.push(v as f32);
        }
    }
}

/// An element the renderer has no use for (edges, materials...), read past.
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Self
    }
}

/// The 1-based line of the first OBJ statement of the kind `error` complains about that does
/// not parse, found by a scan of our own: `tobj` does not say where it stopped.
fn locate_obj_error(text: &str, error: &tobj::LoadError) -> Option<usize> {
    use tobj::LoadError as E;
    let floats_ok = |rest: &[&str], n: usize| {
        rest.len() >= n && rest.iter().take(n).all(|t| t.parse::<f32>().is_ok())
    };
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    let (total_v, total_vt, total_vn) = text.lines().fold((0, 0, 0), |(a, b, c), l| {
        match l.split_whitespace().next() {
            Some("v") => (a + 1, b, c),
            Some("vt") => (a, b + 1, c),
            Some("vn") => (a, b, c + 1),
            _ => (a, b, c),
        }
    });
    // A face index is valid if it is a non-zero integer within the elements defined (counted
    // back from the last one defined so far if negative).
    let index_ok = |s: &str, so_far: i64, total: i64| match s.parse::<i64>() {
        Ok(i) if i > 0 => i <= total,
        Ok(i) if i < 0 => -i <= so_far,
        _ => false,
    };
    for (n, line) in text.lines().enumerate() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        let Some((&keyword, rest)) = tokens.split_first() else {
            continue;
        };
        let bad = match keyword {
            "v" => {
                v += 1;
                matches!(error, E::PositionParseError) && !floats_ok(rest, 3)
            }
            "vt" => {
                vt += 1;
                matches!(error, E::TexcoordParseError) && !floats_ok(rest, 1)
            }
            "vn" => {
                vn += 1;
                matches!(error, E::NormalParseError) && !floats_ok(rest, 3)
            }
            // `tobj` reads `l` (line) statements as faces too, with the same indices.
            "f" | "l" => {
                matches!(
                    error,
                    E::FaceParseError
                        | E::InvalidPolygon
                        | E::FaceVertexOutOfBounds
                        | E::FaceTexCoordOutOfBounds
                        | E::FaceNormalOutOfBounds
                ) && ((keyword == "f" && rest.len() < 3)
                    || rest.iter().any(|corner| {
                        let mut parts = corner.split('/');
                        let pos = parts.next().unwrap_or("");
                        let tex = parts.next().unwrap_or("");
                        let nor = parts.next().unwrap_or("");
                        !index_ok(pos, v, total_v)
                            || (!tex.is_empty() && !index_ok(tex, vt, total_vt))
                            || (!nor.is_empty() && !index_ok(nor, vn, total_vn))
                    }))
            }
            _ => false,
        };
        if bad {
            return Some(n + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Ray;
    use std::path::PathBuf;

    /// A directory of its own for one test, removed when it ends.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(name: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("caustic-mesh-{}-{name}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            Self(dir)
        }

        fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
            let path = self.0.join(name);
            std::fs::write(&path, bytes).unwrap();
            path
        }

        /// `bytes` written to `name` and read with `load` (`load_obj` or `load_ply`), which
        /// must refuse them: the file's path and the error's text.
        fn refused(
            &self,
            name: &str,
            bytes: &[u8],
            load: fn(&Path, &Transform) -> Result<Mesh, MeshError>,
        ) -> (PathBuf, String) {
            let path = self.write(name, bytes);
            let e = load(&path, &Transform::IDENTITY).unwrap_err().to_string();
            (path, e)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    const CUBE_OBJ: &str = "\
# the unit cube [-0.5, 0.5]^3, quads wound outwards
o cube
v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
v -0.5 0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v -0.5 0.5 0.5
v 0.5 0.5 0.5
f 1 5 7 3
f 2 4 8 6
f 1 2 6 5
f 3 7 8 4
f 1 3 4 2
f 5 6 8 7
";

    /// Rays from outside at the centre of every face of the unit cube come back with the
    /// face's normal at distance 4.5.
    fn assert_is_unit_cube(mesh: &Mesh) {
        assert_eq!(mesh.triangle_count(), 12);
        assert!(mesh.is_closed());
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                let mut off = Vec3::new(0.01, 0.02, 0.03);
                off[axis] = 0.0;
                let ray = Ray::new(n * 5.0 + off, -n);
                let hit = mesh.intersect(&ray, f32::INFINITY).expect("face hit");
                assert!((hit.t - 4.5).abs() < 1e-5, "{hit:?}");
                assert!(hit.normal.distance(n) < 1e-6, "{hit:?}");
            }
        }
    }

    #[test]
    fn obj_cube_of_quads_is_triangulated_and_closed() {
        let dir = TempDir::new("obj-cube");
        let path = dir.write("cube.obj", CUBE_OBJ.as_bytes());
        let mesh = load_obj(&path, &Transform::IDENTITY).unwrap();
        assert!(mesh.normals().is_none());
        assert_is_unit_cube(&mesh);
        // Placed by the transform.
        let t = Transform::from_srt(Vec3::splat(2.0), Vec3::ZERO, Vec3::new(0.0, 0.0, -3.0));
        let mesh = load_obj(&path, &t.unwrap()).unwrap();
        assert_eq!(mesh.bounds().max, Vec3::new(1.0, 1.0, -2.0));
    }

    #[test]
    fn obj_triangle_with_normals() {
        let dir = TempDir::new("obj-normals");
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0.6 0.8\nvn 0.6 0 0.8\n\
                    f 1//1 2//2 3//3\n";
        let path = dir.write("tri.obj", text.as_bytes());
        let mesh = load_obj(&path, &Transform::IDENTITY).unwrap();
        assert_eq!(mesh.triangle_count(), 1);
        assert!(!mesh.is_closed());
        let normals = mesh.normals().expect("normals");
        assert_eq!(normals.len(), 3);
        // At the second corner the shading normal is its vertex normal.
        let ray = Ray::new(Vec3::new(0.999, 0.0005, 1.0), -Vec3::Z);
        let hit = mesh.intersect(&ray, f32::INFINITY).unwrap();
        assert_eq!(hit.normal, Vec3::Z);
        assert!(
            hit.shading_normal.distance(Vec3::new(0.0, 0.6, 0.8)) < 1e-2,
            "{hit:?}"
        );
    }

    #[test]
    fn obj_errors_name_the_file_and_line() {
        let dir = TempDir::new("obj-errors");
        let (path, e) = dir.refused(
            "bad.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n",
            load_obj,
        );
        assert!(e.starts_with(&format!("{}:3: ", path.display())), "{e}");
        assert!(e.contains("position"), "{e}");

        let (path, e) = dir.refused(
            "range.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
            load_obj,
        );
        assert!(e.starts_with(&format!("{}:5: ", path.display())), "{e}");

        let (path, e) = dir.refused("empty.obj", b"# nothing\nv 0 0 0\n", load_obj);
        assert_eq!(e, format!("{}: the mesh has no triangles", path.display()));

        let missing = dir.0.join("missing.obj");
        let e = load_obj(&missing, &Transform::IDENTITY).unwrap_err();
        assert!(matches!(e, MeshError::Io { .. }));
        assert!(e.to_string().starts_with(&missing.display().to_string()));
    }

    /// The unit cube in ASCII PLY, faces as quads, with a comment, an extra vertex property
    /// and an extra element to skip.
    fn cube_ply_ascii(with_normals: bool) -> String {
        let mut s = String::from("ply\nformat ascii 1.0\ncomment a cube\nelement vertex 8\n");
        s += "property float x\nproperty float y\nproperty double z\n";
        if with_normals {
            s += "property float nx\nproperty float ny\nproperty float nz\n";
        }
        s += "property uchar red\nelement face 6\nproperty list uchar int vertex_indices\n";
        s += "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
        for i in 0..8 {
            let p = [
                (i & 1) as f32 - 0.5,
                ((i >> 1) & 1) as f32 - 0.5,
                (i >> 2) as f32 - 0.5,
            ];
            s += &format!("{} {} {}", p[0], p[1], p[2]);
            if with_normals {
                let n = Vec3::from(p).normalize();
                s += &format!(" {} {} {}", n.x, n.y, n.z);
            }
            s += " 255\n";
        }
        for f in [
            [0, 4, 6, 2],
            [1, 3, 7, 5],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 2, 3, 1],
            [4, 5, 7, 6],
        ] {
            s += &format!("4 {} {} {} {}\n", f[0], f[1], f[2], f[3]);
        }
        s += "0 1\n";
        s
    }

    #[test]
    fn ascii_ply_cube_with_and_without_normals() {
        let dir = TempDir::new("ply-ascii");
        let path = dir.write("cube.ply", cube_ply_ascii(false).as_bytes());
        let mesh = load_ply(&path, &Transform::IDENTITY).unwrap();
        assert!(mesh.normals().is_none());
        assert_is_unit_cube(&mesh);
        let path = dir.write("smooth.ply", cube_ply_ascii(true).as_bytes());
        let mesh = load_ply(&path, &Transform::IDENTITY).unwrap();
        assert_is_unit_cube(&mesh);
        let normals = mesh.normals().expect("normals");
        assert!(normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
        // A hit near a corner shades with (almost) that corner's normal.
        let ray = Ray::new(Vec3::new(0.499, 0.499, 5.0), -Vec3::Z);
        let hit = mesh.intersect(&ray, f32::INFINITY).unwrap();
        assert!(
            hit.shading_normal.dot(Vec3::ONE.normalize()) > 0.99,
            "{hit:?}"
        );
    }

    /// The PLY `format` line's name: ASCII, or binary in the given byte order.
    fn ply_format(binary: bool, big_endian: bool) -> &'static str {
        match (binary, big_endian) {
            (false, _) => "ascii",
            (true, false) => "binary_little_endian",
            (true, true) => "binary_big_endian",
        }
    }

    /// A binary PLY of one triangle (plus a quad): float positions, `ushort` then `uint`
    /// index lists, in the given byte order.
    fn triangle_ply_binary(big_endian: bool) -> Vec<u8> {
        let format = ply_format(true, big_endian);
        let mut bytes = format!(
            "ply\nformat {format} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 2\nproperty list uchar ushort vertex_indices\n\
             end_header\n"
        )
        .into_bytes();
        let f32_bytes = |v: f32| {
            if big_endian {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let u16_bytes = |v: u16| {
            if big_endian {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        for p in [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ] {
            for c in p {
                bytes.extend(f32_bytes(c));
            }
        }
        bytes.push(3);
        for i in [0u16, 1, 2] {
            bytes.extend(u16_bytes(i));
        }
        bytes.push(4);
        for i in [0u16, 1, 2, 3] {
            bytes.extend(u16_bytes(i));
        }
        bytes
    }

    #[test]
    fn binary_ply_in_both_byte_orders() {
        let dir = TempDir::new("ply-binary");
        for big in [false, true] {
            let path = dir.write("tri.ply", &triangle_ply_binary(big));
            let mesh = load_ply(&path, &Transform::IDENTITY).unwrap();
            // One triangle and a quad fanned into two.
            assert_eq!(mesh.triangle_count(), 3);
            assert_eq!(mesh.positions()[2], Vec3::new(1.0, 1.0, 0.0));
            let hit = mesh
                .intersect(&Ray::new(Vec3::new(0.7, 0.2, 1.0), -Vec3::Z), f32::INFINITY)
                .unwrap();
            assert_eq!(hit.normal, Vec3::Z);
            assert!((hit.t - 1.0).abs() < 1e-6);
        }
        // Cut short: the error names the element.
        let bytes = triangle_ply_binary(false);
        let (path, e) = dir.refused("short.ply", &bytes[..bytes.len() - 3], load_ply);
        assert!(
            e.starts_with(&path.display().to_string()) && e.contains("face"),
            "{e}"
        );
    }

    #[test]
    fn ply_errors_name_the_file_and_line() {
        let dir = TempDir::new("ply-errors");
        let header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
                      property float y\nproperty float z\nelement face 2\n\
                      property list uchar uint vertex_index\nend_header\n";
        let check = |name: &str, body: &str, line: Option<usize>, what: &str| {
            let (path, e) = dir.refused(name, format!("{header}{body}").as_bytes(), load_ply);
            let at = match line {
                Some(l) => format!("{}:{l}: ", path.display()),
                None => format!("{}: ", path.display()),
            };
            assert!(e.starts_with(&at), "expected `{at}...`, got {e}");
            assert!(e.contains(what), "expected `{what}` in {e}");
        };
        let vertices = "0 0 0\n1 0 0\n0 1 0\n";
        check(
            "range.ply",
            &format!("{vertices}3 0 1 2\n3 0 1 3\n"),
            Some(14),
            "vertex 3",
        );
        check(
            "small.ply",
            &format!("{vertices}3 0 1 2\n2 0 1\n"),
            Some(14),
            "at least 3",
        );
        check(
            "number.ply",
            "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n3 0 2 1\n",
            Some(11),
            "vertex",
        );
        check(
            "short.ply",
            &format!("{vertices}3 0 1 2\n"),
            Some(14),
            "end of file",
        );

        let (_, e) = dir.refused(
            "nox.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n",
            load_ply,
        );
        assert!(e.contains("no `x` property"), "{e}");

        let (path, e) = dir.refused("notply.ply", b"solid stl\n", load_ply);
        assert!(e.starts_with(&format!("{}:1: ", path.display())), "{e}");
    }

    /// A square of two triangles (a quad face split in two) and a third triangle, with vertex
    /// colours in uchar, a float face weight, a three-channel `foo`, a two-channel `bar` (not
    /// an attribute) and a property without postfix (skipped). `binary` writes the same data
    /// little-endian.
    fn attribute_ply(binary: bool) -> Vec<u8> {
        let positions = [
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
        ];
        let colours: [[u8; 3]; 5] = [
            [255, 0, 0],
            [0, 255, 0],
            [0, 0, 255],
            [128, 128, 128],
            [0, 0, 0],
        ];
        let faces: [(&[u32], f32); 2] = [(&[0, 1, 2, 3], 0.25), (&[1, 4, 2], 0.75)];
        let format = ply_format(binary, false);
        let mut out = format!(
            "ply\nformat {format} 1.0\nelement vertex 5\nproperty float x\nproperty float y\n\
             property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
             property float foo_x\nproperty float foo_y\nproperty float foo_z\n\
             property float bar_x\nproperty float bar_y\nproperty float confidence\n\
             element face 2\nproperty list uchar int vertex_indices\nproperty float face_weight\n\
             end_header\n"
        )
        .into_bytes();
        for (k, (p, c)) in positions.iter().zip(colours).enumerate() {
            let foo = [k as f32, 10.0 * k as f32, -1.0];
            if binary {
                p.iter()
                    .chain(&foo)
                    .take(3)
                    .for_each(|v| out.extend(v.to_le_bytes()));
                out.extend(c);
                foo.iter()
                    .chain(&[7.0, 8.0, 9.0])
                    .for_each(|v| out.extend(v.to_le_bytes()));
            } else {
                let line = format!(
                    "{} {} {} {} {} {} {} {} {} 7 8 9\n",
                    p[0], p[1], p[2], c[0], c[1], c[2], foo[0], foo[1], foo[2]
                );
                out.extend(line.into_bytes());
            }
        }
        for (f, w) in faces {
            if binary {
                out.push(f.len() as u8);
                f.iter().for_each(|&i| out.extend((i as i32).to_le_bytes()));
                out.extend(w.to_le_bytes());
            } else {
                let idx: Vec<String> = f.iter().map(|i| i.to_string()).collect();
                out.extend(format!("{} {} {w}\n", f.len(), idx.join(" ")).into_bytes());
            }
        }
        out
    }

    /// The attribute called `name` of the mesh's triangle hit by a ray down the z axis at
    /// `(x, y)`.
    fn attribute_at(mesh: &Mesh, name: &str, x: f32, y: f32) -> [f32; 3] {
        let ray = Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
        let hit = mesh
            .intersect(&ray, f32::INFINITY)
            .expect("the ray meets the mesh");
        let index = mesh.attribute_index(name).expect("the attribute exists");
        mesh.eval_attribute(index, &hit.prim)
    }

    #[test]
    fn ply_vertex_and_face_attributes_in_ascii_and_binary() {
        let dir = TempDir::new("ply-attributes");
        let grey = crate::texture::srgb_to_linear(128.0 / 255.0);
        assert!((grey - 0.215_861).abs() < 1e-5);
        for binary in [false, true] {
            let path = dir.write("attributes.ply", &attribute_ply(binary));
            let mesh = load_ply(&path, &Transform::IDENTITY).unwrap();
            assert_eq!(mesh.triangle_count(), 3);
            let names: Vec<(&str, AttributeKind, usize)> = mesh
                .attributes()
                .iter()
                .map(|a| (a.name.as_str(), a.kind, a.channels))
                .collect();
            assert_eq!(
                names,
                [
                    ("vertex_color", AttributeKind::Vertex, 3),
                    ("vertex_foo", AttributeKind::Vertex, 3),
                    ("face_weight", AttributeKind::Face, 1),
                ],
                "binary: {binary}"
            );
            let colour = &mesh.attributes()[0];
            assert_eq!(colour.get(0), [1.0, 0.0, 0.0]);
            assert_eq!(colour.get(2), [0.0, 0.0, 1.0]);
            assert_eq!(colour.get(3), [grey; 3]);
            assert_eq!(mesh.attributes()[1].get(4), [4.0, 40.0, -1.0]);

            // Interpolation at a known point of the triangle (1,0,0), (2,0,0), (1,1,0): the
            // barycentric weights of (1.25, 0.5) are 0.25 (vertex 1), 0.25 (vertex 4) and 0.5
            // (vertex 2).
            let c = attribute_at(&mesh, "vertex_color", 1.25, 0.5);
            let expected = [0.0, 0.25, 0.5];
            for (got, want) in c.iter().zip(expected) {
                assert!((got - want).abs() < 1e-5, "{c:?}");
            }
            let foo = attribute_at(&mesh, "vertex_foo", 1.25, 0.5);
            let want = [
                0.25 * 1.0 + 0.25 * 4.0 + 0.5 * 2.0,
                10.0 * (0.25 + 1.0 + 1.0),
                -1.0,
            ];
            for (got, want) in foo.iter().zip(want) {
                assert!((got - want).abs() < 1e-4, "{foo:?}");
            }
            // A face's value on each triangle of it, whatever the tree's order.
            assert_eq!(attribute_at(&mesh, "face_weight", 0.7, 0.2), [0.25; 3]);
            assert_eq!(attribute_at(&mesh, "face_weight", 0.2, 0.7), [0.25; 3]);
            assert_eq!(attribute_at(&mesh, "face_weight", 1.2, 0.3), [0.75; 3]);
            assert_eq!(mesh.attribute_index("vertex_bar"), None);
            assert_eq!(mesh.attribute_index("vertex_confidence"), None);
        }
    }

    #[test]
    fn ply_attribute_names_follow_mitsuba() {
        let f = ScalarType::Float;
        let specs = |kind, names: &[&str]| -> Vec<(String, usize)> {
            let props: Vec<(&str, ScalarType)> = names.iter().map(|n| (*n, f.clone())).collect();
            attribute_specs(kind, &props)
                .into_iter()
                .map(|s| (s.name, s.fields.len()))
                .collect()
        };
        let v = AttributeKind::Vertex;
        let owned = |x: &[(&str, usize)]| -> Vec<(String, usize)> {
            x.iter().map(|(n, c)| (n.to_string(), *c)).collect()
        };
        assert_eq!(
            specs(v, &["r", "g", "b", "a"]),
            owned(&[("vertex_color", 3)])
        );
        assert_eq!(
            specs(v, &["red", "green", "blue"]),
            owned(&[("vertex_color", 3)])
        );
        assert_eq!(
            specs(
                AttributeKind::Face,
                &["w_r", "w_g", "w_b", "q_1", "t_0", "t_1", "t_2"]
            ),
            owned(&[("face_w_color", 3), ("face_q", 1), ("face_t", 3)])
        );
        // Two or four channels, no postfix, a long postfix, a repeated stem: skipped.
        assert_eq!(
            specs(
                v,
                &[
                    "p_x", "p_y", "s_x", "s_y", "s_z", "s_w", "plain", "n_xx", "p_x"
                ]
            ),
            owned(&[])
        );
        // Mitsuba's own write_ply names.
        assert_eq!(
            specs(
                v,
                &[
                    "vertex_color_r",
                    "vertex_color_g",
                    "vertex_color_b",
                    "vertex_w"
                ]
            ),
            owned(&[("vertex_color", 3), ("vertex_w", 1)])
        );
    }

    #[test]
    fn ply_integer_attributes_are_normalised_and_decoded_from_srgb() {
        assert_eq!(decode(255.0, &ScalarType::UChar), 1.0);
        assert_eq!(decode(0.0, &ScalarType::UChar), 0.0);
        // Mitsuba 3.9.1 reads a ushort 32768 as 0.2140 (sRGB 0.5).
        assert!((decode(32768.0, &ScalarType::UShort) - 0.214_048).abs() < 1e-5);
        assert_eq!(decode(3.5, &ScalarType::Float), 3.5);
        assert_eq!(decode(-127.0, &ScalarType::Char), -1.0);
    }

    #[test]
    fn ply_attribute_errors_name_the_file() {
        let dir = TempDir::new("ply-attribute-errors");
        let many: String = (0..=MAX_MESH_ATTRIBUTES)
            .map(|k| format!("property float a{k}_x\n"))
            .collect();
        let header = format!(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\n{many}element face 1\nproperty list uchar uint vertex_index\nend_header\n"
        );
        let zeros = vec!["0"; MAX_MESH_ATTRIBUTES + 1].join(" ");
        let body = format!("0 0 0 {zeros}\n1 0 0 {zeros}\n0 1 0 {zeros}\n3 0 1 2\n");
        let (_, e) = dir.refused("many.ply", format!("{header}{body}").as_bytes(), load_ply);
        assert!(e.contains("a mesh may have at most 16"), "{e}");
    }
}
