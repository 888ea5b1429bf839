//! Mitsuba's `.serialized` meshes: indexed triangle meshes in zlib-compressed binary.
//!
//! The format, as Mitsuba's `serialized` plugin documents it (little endian throughout):
//!
//! | field | content |
//! | --- | --- |
//! | `u16` | file format identifier `0x041C` |
//! | `u16` | version, 3 or 4 |
//! | | from here on a zlib stream: |
//! | `u32` | flags: `0x0001` vertex normals, `0x0002` texture coordinates, `0x0008` vertex colours, `0x0010` face normals, `0x1000` single, `0x2000` double precision |
//! | string | (version 4 only) the mesh's name, UTF-8, NUL-terminated |
//! | `u64`, `u64` | vertex count, triangle count |
//! | arrays | positions (xyz), normals (xyz), texture coordinates (uv), colours (rgb), each present as its flag says, in `f32` or `f64` |
//! | `u32` array | the triangles' vertex indices |
//!
//! Several meshes may follow one another, each with its own header and zlib stream; the file
//! ends with the offset of each mesh (`u64` in version 4, `u32` in version 3) and their count
//! (`u32`), so that `shape_index` can seek to one.
//!
//! Counts come from the file and are not trusted: they are checked against
//! [`MAX_VERTICES`] and [`MAX_TRIANGLES`] before anything is allocated, and the arrays are
//! read as far as the stream really goes, so a header that lies costs nothing.

use crate::geometry::shape::{Attribute, AttributeKind, Mesh, MeshError};
use crate::geometry::{Transform, Vec3};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The file format identifier.
pub const MAGIC: u16 = 0x041C;

/// Most vertices in one serialized mesh.
pub const MAX_VERTICES: u64 = 50_000_000;

/// Most triangles in one serialized mesh.
pub const MAX_TRIANGLES: u64 = 50_000_000;

const HAS_NORMALS: u32 = 0x0001;
const HAS_TEXCOORDS: u32 = 0x0002;
const HAS_COLORS: u32 = 0x0008;
const FACE_NORMALS: u32 = 0x0010;
const SINGLE_PRECISION: u32 = 0x1000;
const DOUBLE_PRECISION: u32 = 0x2000;

/// One mesh of a serialized file, in its own (object) space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SerializedMesh {
    /// Its name (empty in version 3 files).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, if the file has them.
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates, if the file has them.
    pub texcoords: Option<Vec<[f32; 2]>>,
    /// Vertex colours, if the file has them.
    pub colors: Option<Vec<Vec3>>,
    /// Whether the file asks for face normals (flat shading).
    pub face_normals: bool,
    /// Vertex indices of each triangle.
    pub indices: Vec<[u32; 3]>,
}

/// Why a serialized mesh could not be read.
fn fault(path: &Path, message: impl Into<String>) -> MeshError {
    MeshError::Parse {
        path: path.to_path_buf(),
        line: None,
        message: message.into(),
    }
}

/// Reads mesh `shape_index` (counted from 0) of the serialized file `path`.
pub fn read_serialized(path: &Path, shape_index: u32) -> Result<SerializedMesh, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_serialized(&bytes, shape_index).map_err(|m| fault(path, m))
}

/// Mesh `shape_index` of the serialized file `path`, placed by `transform`, as a [`Mesh`] (its
/// normals kept unless the file asks for face normals; vertex colours as the attribute
/// `vertex_color`, as Mitsuba's `serialized` makes them; texture coordinates not used yet).
pub fn load_serialized(
    path: &Path,
    shape_index: u32,
    transform: &Transform,
) -> Result<Mesh, MeshError> {
    let m = read_serialized(path, shape_index)?;
    let normals = if m.face_normals { None } else { m.normals };
    let attributes = m
        .colors
        .map(|c| {
            let values = c.iter().flat_map(|c| c.to_array()).collect();
            vec![Attribute::new(
                "vertex_color",
                AttributeKind::Vertex,
                3,
                values,
            )]
        })
        .unwrap_or_default();
    Mesh::with_attributes(m.positions, normals, None, m.indices, attributes, transform).map_err(
        |e| MeshError::InFile {
            path: PathBuf::from(path),
            source: Box::new(e),
        },
    )
}

/// [`read_serialized`] over the file's bytes; the error says what is wrong.
pub fn parse_serialized(bytes: &[u8], shape_index: u32) -> Result<SerializedMesh, String> {
    let header = |at: usize| -> Result<u16, String> {
        let h = bytes
            .get(at..at + 4)
            .ok_or_else(|| format!("the file ends at byte {} inside a mesh header", bytes.len()))?;
        let magic = u16::from_le_bytes([h[0], h[1]]);
        let version = u16::from_le_bytes([h[2], h[3]]);
        if magic != MAGIC {
            return Err(format!(
                "not a Mitsuba serialized mesh: the header at byte {at} is {magic:#06x}, not {MAGIC:#06x}"
            ));
        }
        if version != 3 && version != 4 {
            return Err(format!(
                "serialized version {version} is not supported (versions 3 and 4 are)"
            ));
        }
        Ok(version)
    };
    let version = header(0)?;
    let offset = if shape_index == 0 {
        0
    } else {
        let n = bytes.len();
        let count = n
            .checked_sub(4)
            .map(|at| u32::from_le_bytes(bytes[at..n].try_into().unwrap()))
            .ok_or("the file has no table of its meshes")?;
        if shape_index >= count {
            return Err(format!(
                "`shape_index` {shape_index} is out of range: the file has {count} mesh{}",
                if count == 1 { "" } else { "es" }
            ));
        }
        let back = (count - shape_index) as usize;
        let entry = if version == 4 { 8 } else { 4 };
        let at = (back * entry)
            .checked_add(4)
            .and_then(|b| n.checked_sub(b))
            .ok_or("the table of meshes at the end of the file is cut short")?;
        let offset = if version == 4 {
            u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap())
        } else {
            u64::from(u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()))
        };
        let offset = usize::try_from(offset)
            .ok()
            .filter(|&o| o < n)
            .ok_or_else(|| format!("mesh {shape_index} starts at byte {offset}, past the end"))?;
        if header(offset)? != version {
            return Err(format!(
                "mesh {shape_index} has another version than the file's first mesh"
            ));
        }
        offset
    };
    let mut z = flate2::read::ZlibDecoder::new(&bytes[offset + 4..]);
    read_mesh(&mut z, version).map_err(|e| format!("mesh {shape_index}: {e}"))
}

/// Reads exactly `n` bytes, or says how many the stream had.
fn take(r: &mut impl Read, n: usize, what: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    r.take(n as u64)
        .read_to_end(&mut out)
        .map_err(|e| format!("the compressed data are damaged ({e})"))?;
    if out.len() < n {
        return Err(format!(
            "the data end inside the {what} ({} of {n} bytes)",
            out.len()
        ));
    }
    Ok(out)
}

fn read_mesh(r: &mut impl Read, version: u16) -> Result<SerializedMesh, String> {
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes(b[4 * i..4 * i + 4].try_into().unwrap());
    let flags = u32_at(&take(r, 4, "flags")?, 0);
    let double = flags & DOUBLE_PRECISION != 0;
    if double && flags & SINGLE_PRECISION != 0 {
        return Err("the flags ask for both single and double precision".to_string());
    }
    let mut name = Vec::new();
    if version == 4 {
        loop {
            let c = take(r, 1, "mesh name")?[0];
            if c == 0 {
                break;
            }
            if name.len() >= 4096 {
                return Err("the mesh name has no end within 4096 bytes".to_string());
            }
            name.push(c);
        }
    }
    let counts = take(r, 16, "vertex and triangle counts")?;
    let vertices = u64::from_le_bytes(counts[0..8].try_into().unwrap());
    let triangles = u64::from_le_bytes(counts[8..16].try_into().unwrap());
    if vertices > MAX_VERTICES {
        return Err(format!(
            "{vertices} vertices, more than the limit of {MAX_VERTICES} for a mesh"
        ));
    }
    if triangles > MAX_TRIANGLES {
        return Err(format!(
            "{triangles} triangles, more than the limit of {MAX_TRIANGLES} for a mesh"
        ));
    }
    let (vertices, triangles) = (vertices as usize, triangles as usize);
    let mut floats = |dim: usize, what: &str| -> Result<Vec<f32>, String> {
        let size = if double { 8 } else { 4 };
        let b = take(r, vertices * dim * size, what)?;
        Ok(if double {
            b.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()) as f32)
                .collect()
        } else {
            b.chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect()
        })
    };
    let vec3s = |v: Vec<f32>| -> Vec<Vec3> {
        v.chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect()
    };
    let positions = vec3s(floats(3, "vertex positions")?);
    let normals = if flags & HAS_NORMALS != 0 {
        Some(vec3s(floats(3, "vertex normals")?))
    } else {
        None
    };
    let texcoords = if flags & HAS_TEXCOORDS != 0 {
        Some(
            floats(2, "texture coordinates")?
                .chunks_exact(2)
                .map(|c| [c[0], c[1]])
                .collect(),
        )
    } else {
        None
    };
    let colors = if flags & HAS_COLORS != 0 {
        Some(vec3s(floats(3, "vertex colours")?))
    } else {
        None
    };
    let b = take(r, triangles * 12, "triangles")?;
    let indices = (0..triangles)
        .map(|t| {
            [
                u32_at(&b, 3 * t),
                u32_at(&b, 3 * t + 1),
                u32_at(&b, 3 * t + 2),
            ]
        })
        .collect();
    Ok(SerializedMesh {
        name: String::from_utf8_lossy(&name).into_owned(),
        positions,
        normals,
        texcoords,
        colors,
        face_normals: flags & FACE_NORMALS != 0,
        indices,
    })
}

/// A serialized file of `meshes` in version 4 (in `f64` when `double`), with its table of
/// meshes: the inverse of [`parse_serialized`], for writing test files and converting meshes.
pub fn write_serialized(meshes: &[SerializedMesh], double: bool) -> Vec<u8> {
    use flate2::write::ZlibEncoder;
    use std::io::Write;
    let mut out = Vec::new();
    let mut offsets = Vec::new();
    for m in meshes {
        offsets.push(out.len() as u64);
        out.extend_from_slice(&MAGIC.to_le_bytes());
        out.extend_from_slice(&4u16.to_le_bytes());
        let mut flags = if double {
            DOUBLE_PRECISION
        } else {
            SINGLE_PRECISION
        };
        for (present, flag) in [
            (m.normals.is_some(), HAS_NORMALS),
            (m.texcoords.is_some(), HAS_TEXCOORDS),
            (m.colors.is_some(), HAS_COLORS),
            (m.face_normals, FACE_NORMALS),
        ] {
            if present {
                flags |= flag;
            }
        }
        let mut body = Vec::new();
        body.extend_from_slice(&flags.to_le_bytes());
        body.extend_from_slice(m.name.as_bytes());
        body.push(0);
        body.extend_from_slice(&(m.positions.len() as u64).to_le_bytes());
        body.extend_from_slice(&(m.indices.len() as u64).to_le_bytes());
        let mut put = |values: &mut dyn Iterator<Item = f32>| {
            for v in values {
                if double {
                    body.extend_from_slice(&f64::from(v).to_le_bytes());
                } else {
                    body.extend_from_slice(&v.to_le_bytes());
                }
            }
        };
        put(&mut m.positions.iter().flat_map(|p| p.to_array()));
        if let Some(n) = &m.normals {
            put(&mut n.iter().flat_map(|p| p.to_array()));
        }
        if let Some(uv) = &m.texcoords {
            put(&mut uv.iter().flatten().copied());
        }
        if let Some(c) = &m.colors {
            put(&mut c.iter().flat_map(|p| p.to_array()));
        }
        for i in m.indices.iter().flatten() {
            body.extend_from_slice(&i.to_le_bytes());
        }
        let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&body).expect("writing to memory");
        out.extend_from_slice(&z.finish().expect("writing to memory"));
    }
    for o in &offsets {
        out.extend_from_slice(&o.to_le_bytes());
    }
    out.extend_from_slice(&(meshes.len() as u32).to_le_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> SerializedMesh {
        SerializedMesh {
            name: "quad".to_string(),
            positions: vec![
                Vec3::new(-1.0, -1.0, 0.0),
                Vec3::new(1.0, -1.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(-1.0, 1.0, 0.0),
            ],
            normals: Some(vec![Vec3::Z; 4]),
            texcoords: Some(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
            colors: Some(vec![Vec3::new(0.1, 0.2, 0.3); 4]),
            face_normals: false,
            indices: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    fn triangle(z: f32) -> SerializedMesh {
        SerializedMesh {
            name: format!("tri{z}"),
            positions: vec![Vec3::new(0.0, 0.0, z), Vec3::X, Vec3::Y],
            face_normals: true,
            indices: vec![[0, 1, 2]],
            ..Default::default()
        }
    }

    #[test]
    fn every_flag_and_both_precisions_round_trip() {
        for double in [false, true] {
            let bytes = write_serialized(&[quad(), triangle(0.5)], double);
            assert_eq!(parse_serialized(&bytes, 0).unwrap(), quad());
            assert_eq!(parse_serialized(&bytes, 1).unwrap(), triangle(0.5));
        }
        // Double precision is read exactly where f32 can hold the values.
        let mut m = triangle(0.1);
        m.positions[0].z = 0.1;
        let bytes = write_serialized(&[m.clone()], true);
        assert_eq!(parse_serialized(&bytes, 0).unwrap().positions[0].z, 0.1f32);
    }

    #[test]
    fn version_3_files_are_read() {
        // Version 3: no name, 32-bit offsets in the table.
        let v4 = write_serialized(&[triangle(1.0), triangle(2.0)], false);
        let mut meshes = Vec::new();
        let mut starts = Vec::new();
        for k in 0..2u32 {
            let m = triangle(1.0 + k as f32);
            let mut body = Vec::new();
            body.extend_from_slice(&(SINGLE_PRECISION | FACE_NORMALS).to_le_bytes());
            body.extend_from_slice(&3u64.to_le_bytes());
            body.extend_from_slice(&1u64.to_le_bytes());
            for v in m.positions.iter().flat_map(|p| p.to_array()) {
                body.extend_from_slice(&v.to_le_bytes());
            }
            for i in [0u32, 1, 2] {
                body.extend_from_slice(&i.to_le_bytes());
            }
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
            std::io::Write::write_all(&mut z, &body).unwrap();
            starts.push(meshes.len() as u32);
            meshes.extend_from_slice(&MAGIC.to_le_bytes());
            meshes.extend_from_slice(&3u16.to_le_bytes());
            meshes.extend_from_slice(&z.finish().unwrap());
        }
        for s in &starts {
            meshes.extend_from_slice(&s.to_le_bytes());
        }
        meshes.extend_from_slice(&2u32.to_le_bytes());
        let second = parse_serialized(&meshes, 1).unwrap();
        assert_eq!(second.name, "");
        assert_eq!(second.positions, triangle(2.0).positions);
        assert_eq!(
            parse_serialized(&v4, 1).unwrap().positions,
            second.positions
        );
    }

    /// A file of one single-precision mesh whose header claims `vertices` vertices and one
    /// triangle, and holds nothing after the header.
    fn one_mesh_claiming(vertices: u64) -> Vec<u8> {
        let mut body = Vec::new();
        body.extend_from_slice(&SINGLE_PRECISION.to_le_bytes());
        body.push(0);
        body.extend_from_slice(&vertices.to_le_bytes());
        body.extend_from_slice(&1u64.to_le_bytes());
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
        std::io::Write::write_all(&mut z, &body).unwrap();
        let mut file = vec![0x1C, 0x04, 4, 0];
        file.extend_from_slice(&z.finish().unwrap());
        file
    }

    #[test]
    fn bad_files_are_refused_with_the_reason() {
        let bytes = write_serialized(&[quad()], false);
        let err = |b: &[u8], i: u32| parse_serialized(b, i).unwrap_err();
        assert!(err(&bytes, 1).contains("out of range: the file has 1 mesh"));
        assert!(err(b"PLY\n", 0).contains("not a Mitsuba serialized mesh"));
        let mut v9 = bytes.clone();
        v9[2] = 9;
        assert!(err(&v9, 0).contains("version 9"));
        // Cut inside the compressed data: the arrays end early.
        let cut = &bytes[..bytes.len() / 2];
        let e = err(cut, 0);
        assert!(e.contains("end inside") || e.contains("damaged"), "{e}");
        // A header claiming a billion vertices is refused before anything is allocated.
        let huge = one_mesh_claiming(1_000_000_000);
        assert!(err(&huge, 0).contains("more than the limit of 50000000"));
        // Counts within the limit that the data do not back: the arrays end early.
        let short = one_mesh_claiming(1_000_000);
        assert!(err(&short, 0).contains("end inside the vertex positions"));
    }
}
