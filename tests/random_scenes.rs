//! Random scenes rendered at tiny sizes with every integrator: every pixel finite and
//! non-negative, no panic, bounded time. Scenes are generated as TOML text, the format's public
//! contract, so the test follows the readers and render passes as they change: every shape kind
//! (sphere, plane, box, cylinder, cone, rectangle, disk, mesh), every material kind (classic,
//! diffuse, dielectric, conductor), every light kind (point, spot, emitting shapes), with
//! cameras inside glass and inside closed shapes, grazing views along planes, degenerate sizes
//! (2e-3 to 1e3), indices of refraction from 1 to 3, lights inside objects, and empty scenes.
//!
//! `cargo test --test integration random_scenes::` runs 24 cases; `CAUSTIC_RANDOM_SCENES=1000 cargo test
//! --release --test integration random_scenes:: -- --nocapture` is the recorded run (docs/reliability.md).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// A length: mostly ordinary, sometimes degenerate.
fn size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.2f64..3.0,
        // The extremes the format accepts for transformed shapes: scales whose determinant is
        // too small or too large to invert are refused by the reader.
        1 => Just(2e-3),
        1 => Just(1e3),
        1 => 2e-3f64..1e-2,
    ]
}

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![8 => -6.0f64..6.0, 1 => Just(0.0), 1 => -1e3f64..1e3]
}

fn vector() -> impl Strategy<Value = [f64; 3]> {
    [coordinate(), coordinate(), coordinate()]
}

fn colour() -> impl Strategy<Value = [f64; 3]> {
    [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0]
}

fn v(x: [f64; 3]) -> String {
    format!("[{:?}, {:?}, {:?}]", x[0], x[1], x[2])
}

/// One material, as the lines of its table.
fn material() -> impl Strategy<Value = String> {
    prop_oneof![
        (colour(), 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 1.0f64..3.0).prop_map(
            |(c, ambient, diffuse, reflectivity, share, ior)| format!(
                "color = {}\nambient = {ambient:?}\ndiffuse = {diffuse:?}\nspecular = 0.3\n\
                 reflectivity = {reflectivity:?}\ntransparency = {:?}\nrefractive_index = {ior:?}\n",
                v(c),
                (1.0 - reflectivity) * share
            )
        ),
        (colour(), any::<bool>()).prop_map(|(c, two)| format!(
            "type = \"diffuse\"\nreflectance = {}\ntwo_sided = {two}\n",
            v(c)
        )),
        (1.0f64..3.0, 1.0f64..1.5, colour(), prop::bool::weighted(0.3)).prop_map(
            |(int, ext, absorption, absorbs)| {
                let a = if absorbs { v(absorption) } else { v([0.0; 3]) };
                format!(
                    "type = \"dielectric\"\nint_ior = {int:?}\next_ior = {ext:?}\nabsorption = {a}\n"
                )
            }
        ),
        (colour(), any::<bool>()).prop_map(|(c, two)| format!(
            "type = \"conductor\"\nreflectance = {}\ntwo_sided = {two}\n",
            v(c)
        )),
    ]
}

/// Where a generated scene's special cases put things.
#[derive(Clone, Copy, Debug)]
enum Camera {
    /// Outside, looking at the origin.
    Outside,
    /// Inside the first shape (placed around the camera).
    InsideFirstShape,
    /// On a plane, looking along it.
    Grazing,
}

/// A shape: kind (index into [`KINDS`]), centre, size, material index, rotation, emits.
type ShapeSpec = (usize, [f64; 3], f64, usize, [f64; 3], bool);

#[derive(Clone, Debug)]
struct Case {
    camera: Camera,
    eye: [f64; 3],
    materials: Vec<String>,
    shapes: Vec<ShapeSpec>,
    /// (spot?, position, intensity)
    lights: Vec<(bool, [f64; 3], f64)>,
    integrator: usize,
    photons: u32,
    max_depth: u32,
    spp: u32,
    seed: u64,
    light_inside_first: bool,
}

const KINDS: [&str; 8] = [
    "sphere",
    "plane",
    "box",
    "cylinder",
    "cone",
    "rectangle",
    "disk",
    "mesh",
];

fn camera() -> impl Strategy<Value = Camera> {
    prop_oneof![
        3 => Just(Camera::Outside),
        1 => Just(Camera::InsideFirstShape),
        1 => Just(Camera::Grazing),
    ]
}

fn shape() -> impl Strategy<Value = ShapeSpec> {
    (
        0..KINDS.len(),
        vector(),
        size(),
        0usize..4,
        [0.0f64..360.0, 0.0f64..360.0, 0.0f64..360.0],
        prop::bool::weighted(0.15),
    )
}

prop_compose! {
    fn case()(
        camera in camera(),
        eye in vector(),
        materials in prop::collection::vec(material(), 1..4),
        shapes in prop::collection::vec(shape(), 0..6),
        lights in prop::collection::vec((any::<bool>(), vector(), 0.0f64..50.0), 0..3),
        integrator in 0usize..3,
        photons in 0u32..3000,
        max_depth in 1u32..8,
        spp in 1u32..3,
        seed in any::<u64>(),
        light_inside_first in prop::bool::weighted(0.2),
    ) -> Case {
        Case {
            camera,
            eye,
            materials,
            shapes,
            lights,
            integrator,
            photons,
            max_depth,
            spp,
            seed,
            light_inside_first,
        }
    }
}

/// The scene file of `case`; meshes refer to `mesh` (a closed tetrahedron).
fn scene_text(case: &Case, mesh: &Path) -> String {
    let mut s = String::new();
    let mut eye = case.eye;
    let mut look_at = [0.0, 0.0, 0.0];
    if eye[0] == 0.0 && eye[2] == 0.0 {
        // On the y axis the default `up` would be parallel to the view.
        eye[0] = 1.0;
    }
    let first = case.shapes.first();
    match (case.camera, first) {
        (Camera::InsideFirstShape, Some(_)) => look_at = [eye[0] + 1.0, eye[1], eye[2] + 0.5],
        (Camera::Grazing, _) => look_at = [eye[0] + 3.0, eye[1], eye[2]],
        _ => {}
    }
    writeln!(
        s,
        "[camera]\nposition = {}\nlook_at = {}\nwidth = 6\nheight = 4\nsamples_per_pixel = {}\n\
         background = [0.1, 0.2, 0.3]\n",
        v(eye),
        v(look_at),
        case.spp
    )
    .unwrap();
    let integrator = ["whitted", "photon-mapping", "photon-mapping"][case.integrator];
    writeln!(
        s,
        "[render]\nintegrator = \"{integrator}\"\nphotons = {}\nglobal_photons = {}\n\
         global_map = {}\nfinal_gather_rays = 2\nmax_depth = {}\nmax_photon_bounces = 12\n\
         seed = {}\ngather_count = 8\n",
        case.photons,
        case.photons / 2,
        case.integrator == 2,
        case.max_depth,
        case.seed % (1 << 40)
    )
    .unwrap();
    let mut lights = case.lights.clone();
    if case.light_inside_first
        && let Some(&(_, centre, ..)) = first
    {
        lights.push((false, centre, 10.0));
    }
    for (spot, position, intensity) in lights {
        if spot {
            let mut target = [0.0, -1.0, 0.0];
            if target == position {
                target = [1.0, 0.0, 0.0];
            }
            writeln!(
                s,
                "[[lights]]\ntype = \"spot\"\nposition = {}\nlook_at = {}\nintensity = [{intensity:?}, {intensity:?}, {intensity:?}]\ncutoff_angle = 40\n",
                v(position),
                v(target)
            )
            .unwrap();
        } else {
            writeln!(
                s,
                "[[lights]]\ntype = \"point\"\nposition = {}\nenergy = {intensity:?}\n",
                v(position)
            )
            .unwrap();
        }
    }
    for (i, m) in case.materials.iter().enumerate() {
        writeln!(s, "[materials.m{i}]\n{m}").unwrap();
    }
    for (i, &(kind, centre, size, material, rotate, emits)) in case.shapes.iter().enumerate() {
        let mut centre = centre;
        let mut size = size;
        let mut kind = KINDS[kind];
        if i == 0 {
            match case.camera {
                // A closed shape around the camera.
                Camera::InsideFirstShape => {
                    centre = eye;
                    size = size.max(0.5);
                    if !matches!(kind, "sphere" | "box" | "cylinder" | "cone" | "mesh") {
                        kind = "sphere";
                    }
                }
                Camera::Grazing => {
                    kind = "plane";
                    centre = eye;
                }
                Camera::Outside => {}
            }
        }
        let material = material % case.materials.len();
        writeln!(
            s,
            "[[shapes]]\ntype = \"{kind}\"\nmaterial = \"m{material}\""
        )
        .unwrap();
        let transform = |s: &mut String, scale: [f64; 3]| {
            writeln!(
                s,
                "transform = {{ translate = {}, rotate = {}, scale = {} }}",
                v(centre),
                v(rotate),
                v(scale)
            )
            .unwrap();
        };
        match kind {
            "sphere" => writeln!(s, "center = {}\nradius = {size:?}", v(centre)).unwrap(),
            "plane" => writeln!(s, "point = {}\nnormal = [0.0, 1.0, 0.0]", v(centre)).unwrap(),
            "box" => {
                writeln!(s, "size = [{size:?}, {:?}, {size:?}]", size * 0.5).unwrap();
                transform(&mut s, [1.0; 3]);
            }
            "cylinder" | "cone" => {
                writeln!(s, "radius = {size:?}\nheight = {:?}", size * 1.5).unwrap();
                transform(&mut s, [1.0; 3]);
            }
            "rectangle" => {
                writeln!(s, "size = [{size:?}, {size:?}, 1.0]").unwrap();
                transform(&mut s, [1.0; 3]);
            }
            "disk" => {
                writeln!(s, "radius = {size:?}").unwrap();
                transform(&mut s, [1.0; 3]);
            }
            "mesh" => {
                writeln!(s, "file = {:?}", mesh.display().to_string()).unwrap();
                transform(&mut s, [size; 3]);
            }
            _ => unreachable!(),
        }
        if emits && matches!(kind, "sphere" | "box" | "rectangle" | "disk" | "mesh") {
            writeln!(s, "emission = [2.0, 1.5, 1.0]").unwrap();
        }
        writeln!(s).unwrap();
    }
    s
}

fn mesh_file() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("random_scenes");
    std::fs::create_dir_all(&dir).unwrap();
    crate::support::write_in(
        &dir,
        "tetrahedron.obj",
        "v 1 1 1\nv -1 -1 1\nv -1 1 -1\nv 1 -1 -1\nf 1 2 4\nf 1 3 2\nf 1 4 3\nf 2 3 4\n",
    )
}

#[test]
fn random_scenes_render_finite_images_in_bounded_time() {
    let cases = std::env::var("CAUSTIC_RANDOM_SCENES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(24);
    let mesh = mesh_file();
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let counts = std::cell::RefCell::new([0usize; 3]);
    let result = runner.run(&case(), |case| {
        let text = scene_text(&case, &mesh);
        let scene = match caustic::io::scene::toml::parse(&text, Path::new("random.toml")) {
            Ok(scene) => scene,
            // Generated values stay within the format's ranges; a refusal is a bug of the
            // generator or the reader, shown with the file.
            Err(e) => return Err(TestCaseError::fail(format!("{e}\n{text}"))),
        };
        let rendered = caustic::render::render(&scene, &caustic::progress::Progress::hidden());
        for (i, p) in rendered.image.pixels.iter().enumerate() {
            prop_assert!(
                p.is_finite() && p.min_element() >= 0.0,
                "pixel {i} is {p:?}:\n{text}"
            );
        }
        counts.borrow_mut()[case.integrator] += 1;
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    eprintln!(
        "{cases} random scenes: {:?} whitted / photon mapping / with global map",
        counts.borrow()
    );
}
