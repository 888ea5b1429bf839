//! The suite of Mitsuba 3 scenes in `tests/mitsuba_scenes/`, written the way Mitsuba's own
//! documentation and test scenes are (search paths, includes, fragments, `-D` parameters,
//! meshes beside them, serialized files): each must load and render at a tiny budget to finite
//! pixels through the command line, exit 0.
//!
//! The serialized meshes in `tests/mitsuba_scenes/meshes/` are written by [`assets`] through
//! caustic's own writer of the documented format; `serialized_assets_are_up_to_date` checks
//! that the committed files are exactly that, and `tests/mitsuba_scenes/check_serialized.py`
//! checks with the Mitsuba 3 Python package that Mitsuba reads them alike (vertex and
//! triangle counts, bounds). To rewrite them:
//! `cargo test --test integration mitsuba_scenes::write_serialized_assets -- --ignored`.

use caustic::geometry::Vec3;
use caustic::io::mesh::serialized::{SerializedMesh, parse_serialized, write_serialized};
use std::path::{Path, PathBuf};
use std::process::Command;

fn suite() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba_scenes")
}

/// An octahedron split `level` times into four, pushed onto the unit sphere; no normals, so
/// that the reader computes them.
fn octasphere(level: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    let mut f: Vec<[u32; 3]> = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    for _ in 0..level {
        let mut mids = std::collections::HashMap::new();
        let mut mid = |a: u32, b: u32, p: &mut Vec<Vec3>| {
            *mids.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push((p[a as usize] + p[b as usize]).normalize());
                p.len() as u32 - 1
            })
        };
        f = f
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (mid(a, b, &mut p), mid(b, c, &mut p), mid(c, a, &mut p));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    (p, f)
}

/// The serialized files of the suite: name, meshes, double precision.
fn assets() -> Vec<(&'static str, Vec<SerializedMesh>, bool)> {
    let (positions, indices) = octasphere(3);
    let ball = SerializedMesh {
        name: "ball".to_string(),
        positions,
        indices,
        ..Default::default()
    };
    // A floor tile with normals, texture coordinates and colours.
    let tile = SerializedMesh {
        name: "tile".to_string(),
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: Some(vec![Vec3::Z; 4]),
        texcoords: Some(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
        colors: Some(vec![Vec3::new(0.8, 0.6, 0.4); 4]),
        face_normals: false,
        indices: vec![[0, 1, 2], [0, 2, 3]],
    };
    let mut faceted = ball.clone();
    faceted.name = "faceted ball".to_string();
    faceted.face_normals = true;
    vec![
        ("ball_and_tile.serialized", vec![ball, tile], false),
        ("faceted_double.serialized", vec![faceted], true),
    ]
}

#[test]
#[ignore = "rewrites tests/mitsuba_scenes/meshes/*.serialized"]
fn write_serialized_assets() {
    for (name, meshes, double) in assets() {
        std::fs::write(
            suite().join("meshes").join(name),
            write_serialized(&meshes, double),
        )
        .unwrap();
    }
}

#[test]
fn serialized_assets_are_up_to_date() {
    for (name, meshes, double) in assets() {
        let _ = double;
        let committed = std::fs::read(suite().join("meshes").join(name)).unwrap();
        for (i, m) in meshes.iter().enumerate() {
            assert!(
                parse_serialized(&committed, i as u32).unwrap() == *m,
                "mesh {i} of {name} differs from the suite's: rerun write_serialized_assets"
            );
        }
    }
}

#[test]
fn serialized_meshes_read_as_mitsuba_reads_them() {
    // Mitsuba 3.9.1 (check_serialized.py) reads 258 vertices and 512 triangles in the ball,
    // 4 and 2 in the tile, bounds [-1, 1]³ and [-1, 1]² × {0}.
    let file = suite().join("meshes/ball_and_tile.serialized");
    let t = caustic::geometry::Transform::IDENTITY;
    let ball = caustic::io::mesh::serialized::load_serialized(&file, 0, &t).unwrap();
    assert_eq!((ball.positions().len(), ball.triangle_count()), (258, 512));
    let b = ball.bounds();
    assert!((b.min + Vec3::ONE).abs().max_element() < 1e-6);
    assert!((b.max - Vec3::ONE).abs().max_element() < 1e-6);
    let tile = caustic::io::mesh::serialized::load_serialized(&file, 1, &t).unwrap();
    assert_eq!((tile.positions().len(), tile.triangle_count()), (4, 2));
    assert_eq!(tile.normals().unwrap(), &[Vec3::Z; 4]);
    let faceted = suite().join("meshes/faceted_double.serialized");
    let f = caustic::io::mesh::serialized::load_serialized(&faceted, 0, &t).unwrap();
    assert!(
        f.normals().is_none(),
        "the face-normals flag drops the normals"
    );
}

#[test]
fn computed_vertex_normals_are_mitsubas() {
    // The ball stretched to an ellipsoid: the normals Mitsuba 3.9.1 computes for it (printed by
    // mi.traverse(shape)["vertex_normals"] for the same file and to_world), at four vertices.
    let xml = format!(
        r#"<scene version="3.0.0">
            <sensor type="perspective"/>
            <shape type="serialized">
                <string name="filename" value="{}"/>
                <transform name="to_world"><scale x="2"/></transform>
            </shape>
        </scene>"#,
        suite().join("meshes/ball_and_tile.serialized").display()
    );
    let scene = caustic::io::scene::mitsuba::parse(&xml, Path::new("ellipsoid.xml")).unwrap();
    let caustic::geometry::shape::Shape::Mesh(mesh) = &scene.objects[0].shape else {
        panic!("a mesh")
    };
    let normals = mesh.normals().expect("computed normals");
    let mitsuba = [
        (6, [0.45222, 0.891907, 0.0]),
        (20, [0.783, 0.0, 0.622021]),
        (100, [-0.318654, 0.947871, 0.0]),
        (257, [0.39205, -0.517025, -0.760909]),
    ];
    for (i, n) in mitsuba {
        let d = (normals[i] - Vec3::from(n)).abs().max_element();
        assert!(d < 2e-6, "vertex {i}: {} vs Mitsuba's {n:?}", normals[i]);
    }
}

/// Renders `scene` of the suite with `args` at a tiny budget, and checks exit 0, the image's
/// size and that every pixel is finite; returns the standard error (the warnings).
fn render(scene: &str, args: &[&str], size: (u32, u32)) -> String {
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba_scenes");
    std::fs::create_dir_all(&out_dir).unwrap();
    let out = out_dir.join(format!("{scene}.exr"));
    let _ = std::fs::remove_file(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(suite().join(scene))
        .args([
            "--photons",
            "3000",
            "--global-photons",
            "2000",
            "--final-gather-rays",
            "1",
        ])
        .args(["--threads", "2", "-o"])
        .arg(&out)
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(0), "{scene}: {stderr}");
    let image = caustic::io::image::read_exr(&out).unwrap();
    assert_eq!((image.width, image.height), size, "{scene}");
    assert!(
        image.pixels.iter().all(|p| p.is_finite()),
        "{scene}: a pixel is not finite"
    );
    assert!(
        image.pixels.iter().any(|p| p.max_element() > 0.0),
        "{scene}: the image is black"
    );
    stderr
}

#[test]
fn the_box_renders_with_its_fragments_and_defaults() {
    let stderr = render("box.xml", &["-D", "res=20", "-D", "spp=1"], (20, 20));
    // The sampler's pattern is caustic's own: said once, at the sampler.
    assert!(
        stderr.contains("fragments/sensor.xml:") && stderr.contains("sampler"),
        "{stderr}"
    );
}

#[test]
fn the_instances_render() {
    render(
        "instances.xml",
        &["-D", "spp=1", "--width", "24", "--height", "18"],
        (24, 18),
    );
}

#[test]
fn the_thin_lens_crop_renders() {
    // The crop window (60 × 50 of 80 × 60) is the image.
    render("thinlens.xml", &["--spp", "1"], (60, 50));
}

#[test]
fn the_parameters_scene_needs_its_parameters() {
    render(
        "parameters.xml",
        &[
            "-D", "spp=1", "-D", "ior=1.5", "-D", "light=20", "--width", "24", "--height", "16",
        ],
        (24, 16),
    );
    let scene = suite().join("parameters.xml");
    let scene = scene.to_str().unwrap();
    let run = crate::support::caustic(&["render", scene, "-o", "/nonexistent-folder/out.png"]);
    assert_eq!(run.status.code(), Some(2));
    let unused = Path::new(env!("CARGO_TARGET_TMPDIR")).join("unused.png");
    let run = crate::support::caustic(&["render", scene, "-o", unused.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("undefined parameter `$spp`") && stderr.contains("-D spp="),
        "{stderr}"
    );
}

#[test]
fn every_bsdf_renders() {
    // Every BSDF, textures on their parameters, normal and bump maps, from an included library
    // whose images the scene's <path> finds; `$bump` set on the command line.
    render(
        "materials.xml",
        &["-D", "spp=1", "-D", "bump=0.2"],
        (40, 24),
    );
}

#[test]
fn the_studio_renders_as_mitsubas_documentation_scenes_are_written() {
    // A pinhole camera's `focus_distance`, the film's `banner`, a top-level area emitter that
    // the luminaire refers to, a spot light's projected texture, a BMP image: Mitsuba's
    // documentation and test scenes use them.
    let stderr = render("studio.xml", &["-D", "spp=1", "-D", "res=24"], (24, 24));
    assert!(!stderr.contains("focus_distance"), "{stderr}");
}

#[test]
fn a_mitsuba_0_5_scene_renders_with_its_names_upgraded() {
    // camelCase names (`maxDepth`, `toWorld`, `intIOR`, …) read as Mitsuba 3 reads them, with
    // one warning at the version.
    let stderr = render("legacy.xml", &["--spp", "1"], (32, 24));
    assert!(
        stderr.contains("legacy.xml:5:17") && stderr.contains("Mitsuba 0.5.0 scene"),
        "{stderr}"
    );
}

#[test]
fn mesh_attributes_render_as_the_reflectances_they_hold() {
    // Under a white directional light of irradiance π along the camera's axis, each diffuse
    // surface's radiance is its reflectance (`direct`, box filter): the left square's vertices
    // are all pure red, so it renders (1, 0, 0) with G and B exactly 0; each triangle of the
    // face-coloured square its face's colour, constant over the face; the rawconstant rectangle
    // its value. Checked on the pixels whose footprint lies a pixel inside each region.
    render("attributes.xml", &["--spp", "4"], (64, 48));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba_scenes/attributes.xml.exr");
    let image = caustic::io::image::read_exr(&out).unwrap();
    // Pixels per unit in the plane z = 0: 32 half-widths over 5 tan 20°.
    let s = 32.0 / (5.0 * 20f32.to_radians().tan());
    let margin = 1.0 / s;
    // Whether (x, y) is in a region, `m` inside its edges.
    type Inside = fn(f32, f32, f32) -> bool;
    let regions: [(&str, Inside, [f32; 3]); 4] = [
        (
            "all-red vertices",
            |x, y, m| x > -1.7 + m && x < -1.2 - m && y.abs() < 0.5 - m,
            [1.0, 0.0, 0.0],
        ),
        (
            "face 0",
            |x, y, m| x < 0.5 - m && y > -0.5 + m && y < x - 1.5 * m,
            [0.6, 0.3, 0.15],
        ),
        (
            "face 1",
            |x, y, m| x > -0.5 + m && y < 0.5 - m && y > x + 1.5 * m,
            [0.1, 0.4, 0.8],
        ),
        (
            "rawconstant",
            |x, y, m| (x - 1.2).abs() < 0.5 - m && y.abs() < 0.5 - m,
            [0.25, 0.5, 0.75],
        ),
    ];
    for (name, inside, want) in regions {
        let mut n = 0;
        for j in 0..image.height {
            for i in 0..image.width {
                let x = (i as f32 + 0.5 - 32.0) / s;
                let y = (24.0 - (j as f32 + 0.5)) / s;
                if !inside(x, y, margin) {
                    continue;
                }
                let p = image.pixels[(j * image.width + i) as usize];
                for c in 0..3 {
                    let tolerance = if want[c] == 0.0 { 0.0 } else { 1e-4 };
                    assert!(
                        (p[c] - want[c]).abs() <= tolerance,
                        "{name}: pixel ({i}, {j}) is {p}, want {want:?}"
                    );
                }
                n += 1;
            }
        }
        assert!(n >= 20, "{name}: {n} pixels checked");
    }
    // Between the red and the green edge of the vertex-coloured mesh: both, and no blue.
    let mid = image.pixels[(24 * image.width + 12) as usize];
    assert!(mid.x > 0.5 && mid.y > 0.05 && mid.z == 0.0, "{mid}");
}

#[test]
fn every_scene_of_the_suite_is_rendered_by_a_test() {
    let mut scenes: Vec<String> = std::fs::read_dir(suite())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".xml"))
        .collect();
    scenes.sort();
    assert_eq!(
        scenes,
        [
            "attributes.xml",
            "box.xml",
            "instances.xml",
            "legacy.xml",
            "materials.xml",
            "parameters.xml",
            "studio.xml",
            "thinlens.xml"
        ]
    );
}
