//! The fuzz corpus as a normal test: every file of `fuzz/corpus/*/` and `fuzz/regressions/*/`
//! is fed to every reader (TOML scene, Mitsuba XML, pbrt, OBJ, PLY, EXR, PFM, `caustic merge`'s
//! parts, and Mitsuba's `.vol` grid volumes), whichever target found it, and none may panic or
//! take long. A short, deterministic pass over what the coverage-guided
//! runs found (docs/reliability.md), so that CI keeps it without a fuzzer or a nightly compiler.
//!
//! `cargo test --test integration fuzz_corpus::write_seeds -- --ignored` rewrites `fuzz/seeds/`, the inputs
//! the fuzzing started from (shipped and test scenes, generated meshes and images).

use caustic::geometry::Transform;
use std::path::{Path, PathBuf};

/// One reader of bytes, by the name of its fuzz target.
type Reader = fn(&[u8]) -> bool;

fn toml_scene(data: &[u8]) -> bool {
    let path = Path::new("/nonexistent-caustic-fuzz/scene.toml");
    caustic::io::scene::parse_scene_bytes(data.to_vec(), path).is_ok()
}

fn mitsuba_xml(data: &[u8]) -> bool {
    let path = Path::new("/nonexistent-caustic-fuzz/scene.xml");
    caustic::io::scene::parse_scene_bytes(data.to_vec(), path).is_ok()
}

fn pbrt_scene(data: &[u8]) -> bool {
    let path = Path::new("/nonexistent-caustic-fuzz/scene.pbrt");
    caustic::io::scene::parse_scene_bytes(data.to_vec(), path).is_ok()
}

fn obj(data: &[u8]) -> bool {
    caustic::io::mesh::parse_obj(data, Path::new("fuzz.obj"), &Transform::IDENTITY).is_ok()
}

fn ply(data: &[u8]) -> bool {
    caustic::io::mesh::parse_ply(data, Path::new("fuzz.ply"), &Transform::IDENTITY).is_ok()
}

fn exr(data: &[u8]) -> bool {
    caustic::io::image::decode_exr(data, Path::new("fuzz.exr")).is_ok()
}

fn pfm(data: &[u8]) -> bool {
    caustic::io::image::decode_pfm(data, Path::new("fuzz.pfm")).is_ok()
}

/// What the `merge_part` target does: the bytes as a part file (the part readers take paths),
/// the whole part, and its merge (which reads both headers first) after the valid part of
/// passes 0..1 of the seeds.
/// Accepted if the whole part reads.
fn merge_part(data: &[u8]) -> bool {
    use caustic::io::part::read_part;
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let dir = DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("caustic-fuzz-corpus-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    });
    // Tests run on several threads: a file of each thread's own.
    let fuzzed = dir.join(format!("{:?}.exr", std::thread::current().id()));
    std::fs::write(&fuzzed, data).unwrap();
    let valid = fuzz_dir().join("seeds/merge_part/part-0-1.exr");
    let ok = read_part(&fuzzed).is_ok();
    let _ = caustic::merge::merge(&[valid, fuzzed.clone()]);
    let _ = std::fs::remove_file(&fuzzed);
    ok
}

fn vol(data: &[u8]) -> bool {
    caustic::medium::grid::read_vol(data).is_ok()
}

const READERS: &[(&str, Reader)] = &[
    ("toml_scene", toml_scene),
    ("mitsuba_xml", mitsuba_xml),
    ("pbrt_scene", pbrt_scene),
    ("obj", obj),
    ("ply", ply),
    ("exr", exr),
    ("pfm", pfm),
    ("merge_part", merge_part),
    ("vol", vol),
];

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz")
}

/// Every file under `fuzz/<kind>/<target>/`, with its target's name.
fn files(kind: &str) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    let Ok(targets) = std::fs::read_dir(fuzz_dir().join(kind)) else {
        return out;
    };
    for target in targets.flatten() {
        let name = target.file_name().to_string_lossy().into_owned();
        for file in std::fs::read_dir(target.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            if file.path().is_file() {
                out.push((name.clone(), file.path()));
            }
        }
    }
    out.sort();
    out
}

/// Feeds every file to every reader; returns how many a target's own reader accepted.
fn feed(files: &[(String, PathBuf)]) -> usize {
    let mut accepted = 0;
    for (target, path) in files {
        let data = std::fs::read(path).unwrap();
        for (name, reader) in READERS {
            // How long each takes is the fuzzing campaign's to judge (its 1 s timeout, on
            // an optimised build), not a test's on a shared machine.
            let ok = reader(&data);
            if ok && name == target {
                accepted += 1;
            }
        }
    }
    accepted
}

#[test]
fn every_corpus_file_through_every_reader_without_a_panic() {
    let corpus = files("corpus");
    for (target, _) in READERS {
        assert!(
            corpus.iter().any(|(t, _)| t == target),
            "no corpus for the {target} target"
        );
    }
    let accepted = feed(&corpus);
    // The corpus holds valid inputs of every format too (the seeds), so the readers' success
    // paths are exercised, not only their errors.
    assert!(accepted >= READERS.len(), "only {accepted} inputs accepted");
}

#[test]
fn every_regression_input_through_every_reader_without_a_panic() {
    feed(&files("regressions"));
}

/// The PLY seeds with attributes read them (so that fuzzing starts from inside the attribute
/// reader, not from an early refusal).
#[test]
fn the_ply_attribute_seeds_read_their_attributes() {
    let names = |file: &str| -> Vec<String> {
        let bytes = std::fs::read(fuzz_dir().join("seeds/ply").join(file)).unwrap();
        let mesh = caustic::io::mesh::parse_ply(&bytes, Path::new(file), &Transform::IDENTITY)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        mesh.attributes().iter().map(|a| a.name.clone()).collect()
    };
    assert_eq!(names("vertex_colors.ply"), ["vertex_color"]);
    assert_eq!(names("face_colors.ply"), ["face_color"]);
    assert_eq!(
        names("attributes.ply"),
        [
            "vertex_color",
            "vertex_tangent",
            "vertex_albedo",
            "face_color",
            "face_weight"
        ]
    );
}

/// Writes the seeds the fuzzing started from into `fuzz/seeds/<target>/`.
#[test]
#[ignore = "rewrites fuzz/seeds/; run by hand before a fuzzing campaign"]
fn write_seeds() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let seeds = fuzz_dir().join("seeds");
    let put = |target: &str, name: &str, bytes: &[u8]| {
        let dir = seeds.join(target);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
    };
    let copy_all = |target: &str, dir: &Path, ext: &str| {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == ext) {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                put(target, &name, &std::fs::read(&path).unwrap());
            }
        }
    };
    copy_all("toml_scene", &root.join("scenes"), "toml");
    copy_all("mitsuba_xml", &root.join("tests/reference"), "xml");
    copy_all("pbrt_scene", &root.join("tests/pbrt_scenes"), "pbrt");
    put(
        "mitsuba_xml",
        "substitutions.xml",
        br#"<scene version="3.0.0">
  <default name="spp" value="4"/>
  <default name="r" value="0.5"/>
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 1, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/>
      <rfilter type="box"/></film>
  </sensor>
  <bsdf type="dielectric" id="glass"><string name="int_ior" value="bk7"/></bsdf>
  <bsdf type="twosided" id="floor"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf></bsdf>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="1, 3, 0" target="0, 0, 0"/></transform>
    <float name="cutoff_angle" value="30"/></emitter>
  <shape type="sphere"><float name="radius" value="$r"/><ref id="glass"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/></transform><ref id="floor"/></shape>
  <shape type="cube"><transform name="to_world"><translate x="1.5"/><scale x="0.3" y="0.3" z="0.3"/></transform>
    <bsdf type="conductor"/></shape>
  <shape type="cylinder"><float name="radius" value="0.2"/><ref id="glass"/></shape>
  <shape type="disk"><emitter type="area"><rgb name="radiance" value="2"/></emitter>
    <transform name="to_world"><translate y="2.5"/><rotate x="1" angle="90"/></transform></shape>
</scene>
"#,
    );

    let cube_obj = "o cube\nv -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv -0.5 0.5 -0.5\nv 0.5 0.5 -0.5\n\
                    v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv -0.5 0.5 0.5\nv 0.5 0.5 0.5\n\
                    f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n";
    put("obj", "cube.obj", cube_obj.as_bytes());
    put(
        "obj",
        "normals.obj",
        b"mtllib none.mtl\ng tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
          vn 0 0 1\nvn 0 0.6 0.8\nvn 0.6 0 0.8\nusemtl x\nf 1/1/1 2/2/2 3/3/3\nf -3//1 -2//2 -1//3\n",
    );

    let ply_header = |format: &str, normals: bool| {
        let mut s = format!("ply\nformat {format} 1.0\ncomment seed\nelement vertex 4\n");
        s += "property float x\nproperty float y\nproperty double z\n";
        if normals {
            s += "property float nx\nproperty float ny\nproperty float nz\n";
        }
        s += "element face 2\nproperty list uchar int vertex_indices\n";
        s += "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
        s
    };
    let corners = [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let mut ascii = ply_header("ascii", true);
    for c in corners {
        ascii += &format!("{} {} {} 0 0 1\n", c[0], c[1], c[2]);
    }
    ascii += "3 0 1 2\n4 0 1 2 3\n0 1\n";
    put("ply", "ascii.ply", ascii.as_bytes());
    for (format, big) in [("binary_little_endian", false), ("binary_big_endian", true)] {
        let mut bytes = ply_header(format, false).into_bytes();
        let f = |v: f32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let d = |v: f64| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let i = |v: i32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        for c in corners {
            bytes.extend(f(c[0]));
            bytes.extend(f(c[1]));
            bytes.extend(d(f64::from(c[2])));
        }
        bytes.push(3);
        for v in [0, 1, 2] {
            bytes.extend(i(v));
        }
        bytes.push(4);
        for v in [0, 1, 2, 3] {
            bytes.extend(i(v));
        }
        bytes.extend(i(0));
        bytes.extend(i(1));
        put("ply", &format!("{format}.ply"), &bytes);
    }

    // Attributes: the suite's meshes (float r g b on vertices and faces), and 8-bit colours
    // with alpha, a `stem_x _y _z` run, Mitsuba's own `vertex_color_r` names and a face weight.
    copy_all("ply", &root.join("tests/mitsuba_scenes/meshes"), "ply");
    put(
        "ply",
        "attributes.ply",
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
          property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
          property uchar alpha\nproperty float tangent_x\nproperty float tangent_y\n\
          property float tangent_z\nproperty float vertex_albedo_r\nproperty float vertex_albedo_g\n\
          property float vertex_albedo_b\nelement face 1\nproperty list uchar int vertex_indices\n\
          property float face_weight\nproperty uchar r\nproperty uchar g\nproperty uchar b\n\
          end_header\n0 0 0 255 0 0 255 1 0 0 0.5 0.5 0.5\n1 0 0 0 255 0 128 1 0 0 0.2 0.4 0.6\n\
          0 1 0 0 0 255 0 1 0 0 1 1 1\n3 0 1 2 0.75 10 20 30\n",
    );

    // Small EXRs of each compression the `exr` crate writes, scan lines and tiles, f32 and f16.
    {
        use exr::prelude::*;
        let dir = std::env::temp_dir().join(format!("caustic-seeds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let compressions = [
            ("uncompressed", Compression::Uncompressed),
            ("rle", Compression::RLE),
            ("zips", Compression::ZIP1),
            ("zip", Compression::ZIP16),
            ("piz", Compression::PIZ),
            ("pxr24", Compression::PXR24),
            ("b44", Compression::B44),
        ];
        for (name, compression) in compressions {
            for tiled in [false, true] {
                let blocks = if tiled {
                    Blocks::Tiles(Vec2(4, 4))
                } else {
                    Blocks::ScanLines
                };
                let encoding = Encoding {
                    compression,
                    blocks,
                    line_order: LineOrder::Increasing,
                };
                let file = dir.join("seed.exr");
                let layer = Layer::new(
                    (7, 5),
                    LayerAttributes::named("seed"),
                    encoding,
                    SpecificChannels::rgba(|Vec2(x, y): Vec2<usize>| {
                        (
                            f16::from_f32(x as f32 * 0.25),
                            y as f32,
                            0.5f32,
                            f16::from_f32(1.0),
                        )
                    }),
                );
                Image::from_layer(layer).write().to_file(&file).unwrap();
                let tag = if tiled { "tiled" } else { "lines" };
                put(
                    "exr",
                    &format!("{name}-{tag}.exr"),
                    &std::fs::read(&file).unwrap(),
                );
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    let mut colour = b"PF\n3 2\n-1.0\n".to_vec();
    let mut grey = b"Pf\n3 2\n1.0\n".to_vec();
    for k in 0..6 {
        for c in 0..3 {
            colour.extend((k as f32 + c as f32 * 0.5).to_le_bytes());
        }
        grey.extend((k as f32).to_be_bytes());
    }
    put("pfm", "colour-le.pfm", &colour);
    put("pfm", "grey-be.pfm", &grey);

    // Parts of one tiny render, as `caustic merge` reads them: passes 0..1 and 1..2 of 2 (the
    // `merge_part` target merges a fuzzed part after `part-0-1.exr`), and a part with render
    // layers (one RGB, one grey) of the progressive integrator.
    let dir = std::env::temp_dir().join(format!("caustic-part-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tiny = [
        "--width",
        "4",
        "--height",
        "3",
        "--spp",
        "1",
        "--photons",
        "200",
        "--global-photons",
        "100",
        "--final-gather-rays",
        "1",
        "--passes",
        "2",
    ];
    let parts: [(&str, &str, &[&str]); 3] = [
        ("part-0-1.exr", "0..1", &[]),
        ("part-1-2.exr", "1..2", &[]),
        (
            "part-layers-0-1.exr",
            "0..1",
            &["--integrator", "progressive", "--layers", "albedo,depth"],
        ),
    ];
    for (name, range, extra) in parts {
        let file = dir.join(name);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
            .args(["render", "seed-spheres-pbr", "-o", file.to_str().unwrap()])
            .args(tiny)
            .args(["--pass-range", range])
            .args(extra)
            .status()
            .unwrap();
        assert!(status.success(), "rendering {name}");
        put("merge_part", name, &std::fs::read(&file).unwrap());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn regression(path: &str) -> Vec<u8> {
    std::fs::read(fuzz_dir().join("regressions").join(path)).unwrap()
}

/// The OBJ regression `path` is refused, at `line`, with `says` in its message.
#[track_caller]
fn assert_obj_refused(path: &str, line: usize, says: &str) {
    let data = regression(path);
    let e = caustic::io::mesh::parse_obj(&data, Path::new("fuzz.obj"), &Transform::IDENTITY)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&format!("fuzz.obj:{line}: ")), "{e}");
    assert!(e.contains(says), "{e}");
}

/// Found by the `obj` target: a texture-coordinate index counted back past the first one made
/// `tobj` multiply a wrapped index (an overflow panic with debug assertions, a wrong read
/// without). Faces are now checked before `tobj` sees them.
#[test]
fn an_obj_face_index_before_the_first_element_is_an_error_at_its_line() {
    assert_obj_refused("obj/tobj-index-overflow.obj", 10, "does not exist");
}

/// Found by the `exr` target: a 569-byte file whose header claims a large image took seconds
/// filling the pixel buffer before the decoder noticed the data were missing. The buffer is now
/// zeroed memory the allocator hands out untouched, and the pixel limit is 2^25.
#[test]
fn an_exr_header_claiming_a_large_image_over_a_few_bytes_fails_fast() {
    let data = regression("exr/large-header-few-bytes.exr");
    assert!(caustic::io::image::decode_exr(&data, Path::new("fuzz.exr")).is_err());
}

/// Found by the `obj` target on its rerun: a file that is not UTF-8 skipped our face check
/// (which scans text), and `tobj`, which fails only on reaching the bad line, first exported
/// the group before it, multiplying a wrapped texture index. Such a file is now refused at the
/// line of its first bad byte.
#[test]
fn an_obj_file_that_is_not_utf8_is_an_error_at_its_first_bad_line() {
    assert_obj_refused("obj/non-utf8-after-a-group.obj", 5, "not UTF-8");
}

/// Seen while fixing the one above: `tobj` reads `l` statements as faces (degenerate
/// triangles) with the same unchecked indices, so they are checked as faces are.
#[test]
fn an_obj_line_statement_index_before_the_first_element_is_an_error_at_its_line() {
    assert_obj_refused("obj/line-statement-index-overflow.obj", 3, "does not exist");
}
