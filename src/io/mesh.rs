//! Reading triangle meshes: Wavefront OBJ (through `tobj`) and PLY, ASCII or binary of either
//! byte order (through `ply-rs-bw`).
//!
//! Both readers return a [`Mesh`] placed by the transform they are given. Every error names the
//! file and what is wrong with it, with the line where the format is text and the line is known.

use super::scene_toml::grouped;
use crate::geometry::shape::{Mesh, MeshError};
use crate::geometry::{Transform, Vec2, Vec3};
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
        if face.0.len() < 3 {
            return Err(parse_error(
                line_of_face(k),
                format!(
                    "face {k} has {} vertices; a face needs at least 3",
                    face.0.len()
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
        let first = corner(face.0[0])?;
        for pair in face.0[1..].windows(2) {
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
    let positions = vertices.iter().map(|v| v.position).collect();
    let normals = layout
        .normals
        .then(|| vertices.iter().map(|v| v.normal).collect());
    let uvs = layout.uvs.then(|| vertices.iter().map(|v| v.uv).collect());
    Mesh::with_uvs(positions, normals, uvs, indices, transform)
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
            PropertyType::List(..) => Ok(Self {
                normals: normal.iter().all(|&n| n),
                uvs,
            }),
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
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Self {
            position: Vec3::ZERO,
            normal: Vec3::ZERO,
            uv: Vec2::ZERO,
        }
    }

    fn set_property(&mut self, name: &str, property: Property) {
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

/// A PLY face: its vertex indices.
struct Face(Vec<i64>);

impl PropertyAccess for Face {
    fn new() -> Self {
        Self(Vec::new())
    }

    fn set_property(&mut self, name: &str, property: Property) {
        if matches!(name, "vertex_indices" | "vertex_index") {
            // The header check made this an integer list.
            if let Some(v) = integers(property) {
                self.0 = v;
            }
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
        let path = dir.write("bad.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n");
        let e = load_obj(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&format!("{}:3: ", path.display())), "{e}");
        assert!(e.contains("position"), "{e}");

        let path = dir.write(
            "range.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
        );
        let e = load_obj(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&format!("{}:5: ", path.display())), "{e}");

        let path = dir.write("empty.obj", b"# nothing\nv 0 0 0\n");
        let e = load_obj(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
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

    /// A binary PLY of one triangle (plus a quad): float positions, `ushort` then `uint`
    /// index lists, in the given byte order.
    fn triangle_ply_binary(big_endian: bool) -> Vec<u8> {
        let format = if big_endian {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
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
        let path = dir.write("short.ply", &bytes[..bytes.len() - 3]);
        let e = load_ply(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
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
            let path = dir.write(name, format!("{header}{body}").as_bytes());
            let e = load_ply(&path, &Transform::IDENTITY)
                .unwrap_err()
                .to_string();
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

        let path = dir.write(
            "nox.ply",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n",
        );
        let e = load_ply(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no `x` property"), "{e}");

        let path = dir.write("notply.ply", b"solid stl\n");
        let e = load_ply(&path, &Transform::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&format!("{}:1: ", path.display())), "{e}");
    }
}
