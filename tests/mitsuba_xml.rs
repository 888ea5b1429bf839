//! Mitsuba 3 scene files: each supported construct becomes the expected scene values, and each
//! kind of error is reported at the right line and column with the element's XML path.

use caustic::color::Rgb;
use caustic::geometry::shape::Shape;
use caustic::geometry::{Ray, Vec3};
use caustic::io::scene::SceneError;
use caustic::io::scene::mitsuba::parse;
use caustic::light::Light;
use caustic::material::{Conductor, Dielectric, Diffuse, Material};
use caustic::scene::{Integrator, Scene};
use std::path::{Path, PathBuf};

/// A scene whose body is `body`, with a default sensor unless the body has one.
fn scene_xml(body: &str) -> String {
    let sensor = if body.contains("<sensor") {
        ""
    } else {
        r#"<sensor type="perspective"><float name="fov" value="45"/></sensor>"#
    };
    format!("<scene version=\"3.0.0\">\n{sensor}\n{body}\n</scene>\n")
}

#[track_caller]
fn load(text: &str) -> Scene {
    match parse(text, Path::new("test.xml")) {
        Ok(scene) => scene,
        Err(e) => panic!("{e}"),
    }
}

#[track_caller]
fn load_body(body: &str) -> Scene {
    load(&scene_xml(body))
}

#[track_caller]
fn fail(text: &str) -> SceneError {
    match parse(text, Path::new("test.xml")) {
        Ok(_) => panic!("the scene loaded:\n{text}"),
        Err(e) => e,
    }
}

/// The 1-based line and column of the first occurrence of `needle` in `text`, plus `skip`
/// characters (to point inside it).
fn position_of(text: &str, needle: &str, skip: usize) -> (usize, usize) {
    let at = text.find(needle).expect("needle in text") + skip;
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, column)
}

/// Asserts that `e` is at `needle` (plus `skip`) in `text`, about `field`, with a message
/// containing every one of `words`.
#[track_caller]
fn assert_error(
    e: &SceneError,
    text: &str,
    needle: &str,
    skip: usize,
    field: &str,
    words: &[&str],
) {
    let (line, column) = position_of(text, needle, skip);
    assert_eq!((e.line, e.column), (line, column), "position of: {e}");
    assert_eq!(e.field, field, "field of: {e}");
    for w in words {
        assert!(e.message.contains(w), "`{w}` not in: {e}");
    }
}

#[track_caller]
fn close(a: f32, b: f32, what: &str) {
    assert!(
        (a - b).abs() <= 1e-4 * b.abs().max(1.0),
        "{what}: {a} vs {b}"
    );
}

#[track_caller]
fn close_v(a: Vec3, b: Vec3, what: &str) {
    assert!((a - b).abs().max_element() <= 1e-4, "{what}: {a} vs {b}");
}

fn sphere(scene: &Scene, i: usize) -> (Vec3, f32) {
    match &scene.objects[i].shape {
        Shape::Sphere(s) => (s.center, s.radius),
        other => panic!("not a sphere: {other:?}"),
    }
}

/// The normal of the first hit of a ray from `origin` along `dir`.
fn normal_seen(shape: &Shape, origin: Vec3, dir: Vec3) -> Vec3 {
    shape
        .intersect(&Ray::new(origin, dir.normalize()), f32::INFINITY)
        .expect("the ray hits")
        .normal
}

/// A fresh directory for files a test writes.
fn scratch(name: &str) -> PathBuf {
    crate::support::fresh_dir(&format!("mitsuba_xml-{name}"))
}

/// [`scratch`] holding `contents` as the file `file`: the folder and the file's path.
fn scratch_with(name: &str, file: &str, contents: impl AsRef<[u8]>) -> (PathBuf, PathBuf) {
    crate::support::fresh_dir_with(&format!("mitsuba_xml-{name}"), file, contents)
}

// ---------------------------------------------------------------------------------------------
// Camera
// ---------------------------------------------------------------------------------------------

#[test]
fn a_bare_sensor_takes_mitsubas_defaults() {
    let scene = load(r#"<scene version="3.0.0"><sensor type="perspective"/></scene>"#);
    let c = &scene.camera;
    assert_eq!((c.width, c.height), (768, 576));
    close_v(c.position, Vec3::ZERO, "position");
    close_v(c.look_at, Vec3::Z, "looks along +z");
    close_v(c.up, Vec3::Y, "up");
    // focal_length 50mm on a 36 × 24 mm film: a diagonal fov of 46.793°, which on a 4:3 film
    // is 2·atan(0.6·tan(23.3965°)) = 29.1055° vertically.
    close(c.fov_y_degrees().unwrap(), 29.105_46, "vertical fov");
    assert_eq!(scene.settings.samples_per_pixel, 4);
    assert_eq!(scene.settings.integrator, Integrator::Progressive);
    assert_eq!(scene.background, Rgb::ZERO);
}

fn camera_with(fov: &str, axis: Option<&str>, width: u32, height: u32) -> Scene {
    let axis = axis.map_or(String::new(), |a| {
        format!(r#"<string name="fov_axis" value="{a}"/>"#)
    });
    load_body(&format!(
        r#"<sensor type="perspective">
            <float name="fov" value="{fov}"/>{axis}
            <film type="hdrfilm">
                <integer name="width" value="{width}"/>
                <integer name="height" value="{height}"/>
                <rfilter type="box"/>
            </film>
        </sensor>"#
    ))
}

#[test]
fn fov_axes_convert_to_the_vertical_fov() {
    // x (the default): tan(fy/2) = tan(45°) / (4/3) = 0.75, fy = 2·36.8699°.
    close(
        camera_with("90", None, 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        73.739_8,
        "x default",
    );
    close(
        camera_with("90", Some("x"), 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        73.739_8,
        "x",
    );
    close(
        camera_with("50", Some("y"), 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        50.0,
        "y",
    );
    // diagonal: half-diagonal tan(45°) = 1, half-height 1·3/5, fy = 2·atan(0.6).
    close(
        camera_with("90", Some("diagonal"), 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        61.927_5,
        "diagonal",
    );
    // smaller / larger: on a landscape film the smaller axis is y, the larger x.
    close(
        camera_with("50", Some("smaller"), 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        50.0,
        "smaller",
    );
    close(
        camera_with("90", Some("larger"), 640, 480)
            .camera
            .fov_y_degrees()
            .unwrap(),
        73.739_8,
        "larger",
    );
    // On a portrait film 480 × 640 the smaller axis is x: fy = 2·atan(tan(30°)·4/3).
    close(
        camera_with("60", Some("smaller"), 480, 640)
            .camera
            .fov_y_degrees()
            .unwrap(),
        75.178_2,
        "portrait",
    );
    close(
        camera_with("60", Some("larger"), 480, 640)
            .camera
            .fov_y_degrees()
            .unwrap(),
        60.0,
        "portrait larger",
    );
}

#[test]
fn a_lookat_gives_the_camera_frame_with_x_to_the_left() {
    let scene = load_body(
        r#"<sensor type="perspective">
            <float name="fov" value="40"/>
            <transform name="to_world">
                <lookat origin="1, 2, 3" target="1, 2, 0" up="0, 1, 0"/>
            </transform>
        </sensor>"#,
    );
    let c = &scene.camera;
    close_v(c.position, Vec3::new(1.0, 2.0, 3.0), "position");
    close_v((c.look_at - c.position).normalize(), -Vec3::Z, "forward");
    close_v(c.up, Vec3::Y, "up");
    // Mitsuba's +x is up × dir = y × (−z) = −x: the left of the image. Our camera's right edge
    // must therefore look towards +x.
    let rays = c.rays();
    let right = rays
        .ray(c.width as f32, c.height as f32 * 0.5, (0.5, 0.5))
        .dir;
    assert!(right.x > 0.0, "{right}");
}

#[test]
fn a_camera_matrix_is_read_for_its_frame() {
    // Rotating Mitsuba's camera (looking along +z) by 180° about y makes it look along −z;
    // then it is lifted to y = 1. A uniform scale changes nothing.
    let scene = load_body(
        r#"<sensor type="perspective">
            <transform name="to_world">
                <scale value="3"/>
                <rotate y="1" angle="180"/>
                <translate x="0" y="1" z="5"/>
            </transform>
        </sensor>"#,
    );
    let c = &scene.camera;
    close_v(c.position, Vec3::new(0.0, 1.0, 5.0), "position");
    close_v((c.look_at - c.position).normalize(), -Vec3::Z, "forward");
    close_v(c.up, Vec3::Y, "up");

    // The same frame as a row-major matrix.
    let scene = load_body(
        r#"<sensor type="perspective">
            <transform name="to_world">
                <matrix value="-1 0 0 0  0 1 0 1  0 0 -1 5  0 0 0 1"/>
            </transform>
        </sensor>"#,
    );
    close_v(
        scene.camera.position,
        Vec3::new(0.0, 1.0, 5.0),
        "matrix position",
    );
    close_v(
        (scene.camera.look_at - scene.camera.position).normalize(),
        -Vec3::Z,
        "matrix forward",
    );
}

#[test]
fn cameras_that_cannot_be_represented_are_rejected() {
    let text = scene_xml(
        r#"<sensor type="perspective">
            <transform name="to_world"><scale x="-1"/></transform>
        </sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<transform",
        0,
        "scene/sensor/transform[@name='to_world']",
        &["mirrors"],
    );

    let text = scene_xml(
        r#"<sensor type="perspective">
            <transform name="to_world"><scale x="2"/></transform>
        </sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<transform",
        0,
        "scene/sensor/transform[@name='to_world']",
        &["distort"],
    );

    let text = scene_xml(r#"<sensor type="thinlens"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<sensor",
        0,
        "scene/sensor/float[@name='aperture_radius']",
        &["needs its `aperture_radius`"],
    );

    let text = scene_xml(
        r#"<sensor type="perspective">
            <float name="fov" value="40"/>
            <string name="fov_axis" value="diag"/>
        </sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"diag\"",
        1,
        "scene/sensor/string[@name='fov_axis']",
        &["fov_axis", "diagonal"],
    );
}

#[test]
fn clipping_planes_are_checked_and_ignored() {
    let scene = load_body(
        r#"<sensor type="perspective">
            <float name="near_clip" value="0.1"/>
            <float name="far_clip" value="100"/>
        </sensor>"#,
    );
    assert_eq!(scene.camera.width, 768);
    let text = scene_xml(
        r#"<sensor type="perspective">
            <float name="near_clip" value="10"/>
            <float name="far_clip" value="1"/>
        </sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"1\"",
        1,
        "scene/sensor/float[@name='far_clip']",
        &["near_clip"],
    );
}

#[test]
fn films_filters_and_samplers() {
    // No filter: Mitsuba's default is gaussian; caustic accepts it and uses its box average.
    let scene = load_body(
        r#"<sensor type="perspective">
            <film type="hdrfilm">
                <integer name="width" value="32"/>
                <integer name="height" value="24"/>
                <string name="pixel_format" value="rgba"/>
                <string name="component_format" value="float32"/>
            </film>
            <sampler type="independent">
                <integer name="sample_count" value="10"/>
                <integer name="seed" value="7"/>
            </sampler>
        </sensor>"#,
    );
    assert_eq!((scene.camera.width, scene.camera.height), (32, 24));
    assert_eq!(scene.settings.samples_per_pixel, 10);
    assert_eq!(scene.settings.seed, 7);

    // Samplers that stratify round the count up as Mitsuba does.
    for (kind, asked, got) in [
        ("stratified", 10, 16),
        ("ldsampler", 10, 16),
        ("ldsampler", 17, 64),
        ("orthogonal", 10, 25),
        ("multijitter", 10, 12),
        ("multijitter", 64, 64),
    ] {
        let scene = load_body(&format!(
            r#"<sensor type="perspective">
                <sampler type="{kind}"><integer name="sample_count" value="{asked}"/></sampler>
            </sensor>"#
        ));
        assert_eq!(scene.settings.samples_per_pixel, got, "{kind} {asked}");
    }

    let text = scene_xml(
        r#"<sensor type="perspective">
            <film type="hdrfilm"><rfilter type="bilinear"/></film>
        </sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "bilinear",
        0,
        "scene/sensor/film/rfilter",
        &["unknown reconstruction filter type", "`gaussian`"],
    );
}

// ---------------------------------------------------------------------------------------------
// Transforms and shapes
// ---------------------------------------------------------------------------------------------

#[test]
fn transform_operations_compose_in_document_order() {
    let scene = load_body(
        r#"<shape type="sphere">
            <transform name="to_world"><scale value="2"/><translate x="1"/></transform>
        </shape>
        <shape type="sphere">
            <transform name="to_world"><translate x="1"/><scale value="2"/></transform>
        </shape>
        <shape type="sphere">
            <transform name="to_world"><translate value="1, 0, 0"/><rotate z="1" angle="90"/></transform>
        </shape>
        <shape type="sphere">
            <point name="center" x="1" y="0" z="0"/>
            <float name="radius" value="0.5"/>
            <transform name="to_world"><rotate value="0, 0, 1" angle="90"/><scale value="4"/></transform>
        </shape>"#,
    );
    // scale then translate: the unit sphere grows to radius 2, then moves to x = 1.
    let (c, r) = sphere(&scene, 0);
    close_v(c, Vec3::X, "scale, translate");
    close(r, 2.0, "radius");
    // translate then scale: the offset is scaled too.
    let (c, r) = sphere(&scene, 1);
    close_v(c, Vec3::new(2.0, 0.0, 0.0), "translate, scale");
    close(r, 2.0, "radius");
    // translate then rotate 90° about +z (right-handed): x goes to y.
    let (c, _) = sphere(&scene, 2);
    close_v(c, Vec3::Y, "translate, rotate");
    // centre and radius come before to_world: (1,0,0) → rotated to (0,1,0) → scaled to (0,4,0).
    let (c, r) = sphere(&scene, 3);
    close_v(c, Vec3::new(0.0, 4.0, 0.0), "center, rotate, scale");
    close(r, 2.0, "radius 0.5 · 4");
}

#[test]
fn matrices_and_lookats_place_shapes() {
    let scene = load_body(
        r#"<shape type="sphere">
            <transform name="to_world">
                <matrix value="2 0 0 1  0 2 0 2  0 0 2 3  0 0 0 1"/>
            </transform>
        </shape>
        <shape type="sphere">
            <transform name="to_world">
                <matrix value="1 0 0  0 1 0  0 0 1"/>
                <lookat origin="0, 0, 5" target="0, 0, 0"/>
            </transform>
        </shape>"#,
    );
    let (c, r) = sphere(&scene, 0);
    close_v(c, Vec3::new(1.0, 2.0, 3.0), "matrix translation");
    close(r, 2.0, "matrix scale");
    let (c, r) = sphere(&scene, 1);
    close_v(c, Vec3::new(0.0, 0.0, 5.0), "lookat origin");
    close(r, 1.0, "lookat keeps the size");
}

#[test]
fn rectangles_and_disks_face_their_transformed_z_and_can_be_flipped() {
    let scene = load_body(
        r#"<shape type="rectangle">
            <transform name="to_world"><scale value="20"/><rotate x="1" angle="-90"/></transform>
        </shape>
        <shape type="rectangle">
            <boolean name="flip_normals" value="true"/>
            <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        </shape>
        <shape type="disk">
            <transform name="to_world"><scale value="0.5"/><translate z="2"/></transform>
        </shape>"#,
    );
    let down = -Vec3::Y;
    let above = Vec3::new(15.0, 1.0, 0.0);
    // The floor (rotated −90° about x: +z → +y) is 40 × 40: a point at x = 15 is on it.
    close_v(
        normal_seen(&scene.objects[0].shape, above, down),
        Vec3::Y,
        "floor normal",
    );
    let above = Vec3::new(0.5, 1.0, 0.0);
    close_v(
        normal_seen(&scene.objects[1].shape, above, down),
        -Vec3::Y,
        "flipped normal",
    );
    let disk = &scene.objects[2].shape;
    close_v(
        normal_seen(disk, Vec3::new(0.4, 0.0, 5.0), -Vec3::Z),
        Vec3::Z,
        "disk normal",
    );
    assert!(
        disk.intersect(&Ray::new(Vec3::new(0.6, 0.0, 5.0), -Vec3::Z), f32::INFINITY)
            .is_none(),
        "the disk has radius 0.5"
    );
    // Area 4 · 20² for the floor, π · 0.5² for the disk.
    close(scene.objects[0].shape.area().unwrap(), 1600.0, "floor area");
    close(
        scene.objects[2].shape.area().unwrap(),
        std::f32::consts::PI * 0.25,
        "disk area",
    );
}

#[test]
fn cubes_are_mitsubas_two_unit_cube() {
    let scene = load_body(
        r#"<shape type="cube"><transform name="to_world"><translate x="1"/></transform></shape>"#,
    );
    let b = scene.objects[0].shape.bounds().unwrap();
    close_v(b.min, Vec3::new(0.0, -1.0, -1.0), "min");
    close_v(b.max, Vec3::new(2.0, 1.0, 1.0), "max");
}

#[test]
fn cylinders_run_from_p0_to_p1_and_are_open() {
    let scene = load_body(
        r#"<shape type="cylinder">
            <point name="p0" x="1" y="0" z="0"/>
            <point name="p1" x="3" y="0" z="0"/>
            <float name="radius" value="0.5"/>
        </shape>
        <shape type="cylinder"/>"#,
    );
    let s = &scene.objects[0].shape;
    assert!(!s.is_closed(), "Mitsuba's cylinder has no caps");
    let b = s.bounds().unwrap();
    close_v(b.min, Vec3::new(1.0, -0.5, -0.5), "min");
    close_v(b.max, Vec3::new(3.0, 0.5, 0.5), "max");
    // From above, the side is met at y = 0.5 with an upward normal.
    let hit = s
        .intersect(&Ray::new(Vec3::new(2.0, 5.0, 0.0), -Vec3::Y), f32::INFINITY)
        .unwrap();
    close(hit.point.y, 0.5, "side");
    close_v(hit.normal, Vec3::Y, "side normal");
    // Along its axis a ray passes through the open ends.
    assert!(
        s.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), f32::INFINITY)
            .is_none()
    );
    // The default: radius 1 along +z from 0 to 1.
    let b = scene.objects[1].shape.bounds().unwrap();
    close_v(b.min, Vec3::new(-1.0, -1.0, 0.0), "default min");
    close_v(b.max, Vec3::new(1.0, 1.0, 1.0), "default max");
}

#[test]
fn meshes_are_read_relative_to_the_scene_and_placed() {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n";
    let (dir, _) = scratch_with("meshes", "tri.obj", tri);
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    crate::support::write_in(
        &dir,
        "sub/quad.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
    );
    let text = scene_xml(
        r#"<shape type="obj">
            <string name="filename" value="tri.obj"/>
            <boolean name="face_normals" value="true"/>
            <transform name="to_world"><translate z="2"/></transform>
        </shape>
        <shape type="ply">
            <string name="filename" value="sub/quad.ply"/>
            <boolean name="flip_normals" value="true"/>
        </shape>"#,
    );
    let scene = parse(&text, &dir.join("scene.xml")).unwrap_or_else(|e| panic!("{e}"));
    let Shape::Mesh(tri) = &scene.objects[0].shape else {
        panic!("not a mesh");
    };
    assert_eq!(tri.triangle_count(), 1);
    assert!(
        tri.normals().is_none(),
        "face_normals drops the vertex normals"
    );
    let b = tri.bounds();
    close_v(b.min, Vec3::new(0.0, 0.0, 2.0), "placed");
    let quad = &scene.objects[1].shape;
    let Shape::Mesh(m) = quad else {
        panic!("not a mesh");
    };
    assert_eq!(m.triangle_count(), 2);
    // Wound counter-clockwise about +z, flipped to face −z.
    close_v(
        normal_seen(quad, Vec3::new(0.3, 0.6, 1.0), -Vec3::Z),
        -Vec3::Z,
        "flipped mesh",
    );

    let text =
        scene_xml(r#"<shape type="obj"><string name="filename" value="missing.obj"/></shape>"#);
    let e = parse(&text, &dir.join("scene.xml")).expect_err("no such file");
    assert_error(
        &e,
        &text,
        "missing.obj",
        0,
        "scene/shape/string[@name='filename']",
        &["missing.obj"],
    );
}

/// Mitsuba 3's `Shape` constructor gives an emitting shape without a BSDF a black diffuse:
/// an area light reflects nothing unless it names a BSDF (as it did in a Mitsuba 0.6 file,
/// whose default stays grey). Read as grey, the strip of a textured emitter reflected the lit
/// floor back into the image, 2–3 % of its brightness, where Mitsuba's is its emission alone.
#[test]
fn emitting_shapes_without_a_bsdf_are_black_as_in_mitsuba_3() {
    let diffuse = |r: f32| Material::Diffuse(Diffuse::new(Rgb::splat(r)));
    let body = r#"<shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
        <shape type="sphere"/>"#;
    let scene = load_body(body);
    assert_eq!(scene.materials[scene.objects[0].material], diffuse(0.0));
    assert_eq!(scene.materials[scene.objects[1].material], diffuse(0.5));
    let legacy = scene_xml(body).replace("version=\"3.0.0\"", "version=\"0.6.0\"");
    let scene = load(&legacy);
    assert_eq!(scene.materials[scene.objects[0].material], diffuse(0.5));
    assert_eq!(scene.objects[0].material, scene.objects[1].material);
}

#[test]
fn shapes_default_to_a_one_sided_grey_diffuse() {
    let scene = load_body(r#"<shape type="sphere"/><shape type="cube"/>"#);
    assert_eq!(scene.materials.len(), 1, "one shared default");
    assert_eq!(scene.objects[0].material, scene.objects[1].material);
    assert_eq!(
        scene.materials[0],
        Material::Diffuse(Diffuse::new(Rgb::splat(0.5)))
    );
    let (c, r) = sphere(&scene, 0);
    assert_eq!((c, r), (Vec3::ZERO, 1.0));
}

// ---------------------------------------------------------------------------------------------
// Materials
// ---------------------------------------------------------------------------------------------

fn material_of(scene: &Scene, object: usize) -> &Material {
    &scene.materials[scene.objects[object].material]
}

#[test]
fn bsdfs_and_their_defaults() {
    let scene = load_body(
        r#"<shape type="sphere"><bsdf type="diffuse"/></shape>
        <shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf></shape>
        <shape type="sphere"><bsdf type="diffuse"><float name="reflectance" value="0.25"/></bsdf></shape>
        <shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="0.75"/></bsdf></shape>
        <shape type="sphere"><bsdf type="dielectric"/></shape>
        <shape type="sphere"><bsdf type="conductor"/></shape>
        <shape type="sphere"><bsdf type="conductor">
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
        </bsdf></shape>
        <shape type="sphere"><bsdf type="dielectric">
            <rgb name="specular_reflectance" value="1"/>
            <rgb name="specular_transmittance" value="0.2, 1, 0.2"/>
        </bsdf></shape>"#,
    );
    let diffuse = |r: Rgb| Material::Diffuse(Diffuse::new(r));
    assert_eq!(*material_of(&scene, 0), diffuse(Rgb::splat(0.5)));
    assert_eq!(*material_of(&scene, 1), diffuse(Rgb::new(0.1, 0.2, 0.3)));
    assert_eq!(*material_of(&scene, 2), diffuse(Rgb::splat(0.25)));
    assert_eq!(*material_of(&scene, 3), diffuse(Rgb::splat(0.75)));
    // Mitsuba's defaults: bk7 inside, air outside.
    assert_eq!(
        *material_of(&scene, 4),
        Material::Dielectric(Dielectric {
            dispersion: None,
            int_ior: 1.5046,
            ext_ior: 1.000277,
            absorption: Rgb::ZERO,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
        })
    );
    assert_eq!(
        *material_of(&scene, 5),
        Material::Conductor(Conductor {
            reflectance: Rgb::ONE.into(),
            complex_ior: None,
            two_sided: false
        })
    );
    assert_eq!(
        *material_of(&scene, 6),
        Material::Conductor(Conductor {
            reflectance: Rgb::new(0.9, 0.8, 0.7).into(),
            complex_ior: None,
            two_sided: false
        })
    );
    let Material::Dielectric(tinted) = material_of(&scene, 7) else {
        panic!("shape 7 is a dielectric");
    };
    assert_eq!(tinted.specular_reflectance, Rgb::ONE.into());
    assert_eq!(
        tinted.specular_transmittance,
        Rgb::new(0.2, 1.0, 0.2).into()
    );
}

#[test]
fn named_indices_of_refraction_are_mitsubas() {
    for (name, value) in [
        ("vacuum", 1.0),
        ("air", 1.000277),
        ("water", 1.333),
        ("bk7", 1.5046),
        ("BK7", 1.5046),
        ("acrylic glass", 1.49),
        ("polypropylene", 1.49),
        ("fused quartz", 1.458),
        ("diamond", 2.419),
    ] {
        let scene = load_body(&format!(
            r#"<shape type="sphere"><bsdf type="dielectric">
                <string name="int_ior" value="{name}"/>
                <float name="ext_ior" value="1.25"/>
            </bsdf></shape>"#
        ));
        let Material::Dielectric(d) = material_of(&scene, 0) else {
            panic!("not a dielectric");
        };
        assert_eq!((d.int_ior, d.ext_ior), (value, 1.25), "{name}");
    }
    let text = scene_xml(
        r#"<shape type="sphere"><bsdf type="dielectric"><string name="int_ior" value="acrylic"/></bsdf></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"acrylic\"",
        1,
        "scene/shape/bsdf/string[@name='int_ior']",
        &["unknown material", "acrylic glass"],
    );
}

#[test]
fn twosided_wraps_a_diffuse_or_a_conductor() {
    let scene = load_body(
        r#"<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8"/></bsdf>
        <shape type="rectangle"><bsdf type="twosided"><ref id="white"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="twosided"><bsdf type="conductor"/></bsdf></shape>
        <shape type="rectangle"><ref id="white"/></shape>"#,
    );
    assert_eq!(
        *material_of(&scene, 0),
        Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.8).into(),
            two_sided: true
        })
    );
    assert_eq!(
        *material_of(&scene, 1),
        Material::Conductor(Conductor {
            reflectance: Rgb::ONE.into(),
            complex_ior: None,
            two_sided: true
        })
    );
    assert_eq!(
        *material_of(&scene, 2),
        Material::Diffuse(Diffuse::new(Rgb::splat(0.8)))
    );
    let text = scene_xml(
        r#"<shape type="sphere"><bsdf type="twosided"><bsdf type="dielectric"/></bsdf></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<bsdf type=\"dielectric\"",
        0,
        "scene/shape/bsdf/bsdf",
        &["dielectric"],
    );
}

#[test]
fn references_share_materials_wherever_they_are_defined() {
    let scene = load_body(
        r#"<shape type="sphere"><ref id="later"/></shape>
        <shape type="sphere"><bsdf type="diffuse" id="inner"><rgb name="reflectance" value="0.2"/></bsdf></shape>
        <shape type="sphere"><ref name="bsdf" id="inner"/></shape>
        <bsdf type="conductor" id="later"/>
        <shape type="sphere"><ref id="later"/></shape>"#,
    );
    // A reference may come before the definition, and an id may be on a nested BSDF.
    assert_eq!(scene.objects[0].material, scene.objects[3].material);
    assert_eq!(scene.objects[1].material, scene.objects[2].material);
    assert_eq!(scene.materials.len(), 2);
    assert!(matches!(material_of(&scene, 0), Material::Conductor(_)));
}

// ---------------------------------------------------------------------------------------------
// Lights
// ---------------------------------------------------------------------------------------------

#[test]
fn point_spot_and_area_emitters() {
    let scene = load_body(
        r#"<emitter type="point"/>
        <emitter type="point">
            <point name="position" value="3, 8, 0"/>
            <rgb name="intensity" value="100, 50, 25"/>
        </emitter>
        <emitter type="point">
            <transform name="to_world"><translate x="1" y="2" z="3"/></transform>
            <float name="intensity" value="5"/>
        </emitter>
        <emitter type="spot">
            <transform name="to_world"><lookat origin="0, 5, 3" target="0, 0, 0"/></transform>
        </emitter>
        <emitter type="spot">
            <float name="cutoff_angle" value="32"/>
            <float name="beam_width" value="26"/>
            <spectrum name="intensity" value="60"/>
        </emitter>
        <shape type="rectangle">
            <emitter type="area"><rgb name="radiance" value="12, 12, 12"/></emitter>
        </shape>
        <shape type="sphere"><emitter type="area"/></shape>"#,
    );
    assert_eq!(scene.lights.len(), 7);
    let Light::Point(p) = &scene.lights[0] else {
        panic!()
    };
    assert_eq!((p.position, p.intensity), (Vec3::ZERO, Rgb::ONE));
    let Light::Point(p) = &scene.lights[1] else {
        panic!()
    };
    assert_eq!(
        (p.position, p.intensity),
        (Vec3::new(3.0, 8.0, 0.0), Rgb::new(100.0, 50.0, 25.0))
    );
    let Light::Point(p) = &scene.lights[2] else {
        panic!()
    };
    assert_eq!(
        (p.position, p.intensity),
        (Vec3::new(1.0, 2.0, 3.0), Rgb::splat(5.0))
    );
    let Light::Spot(s) = &scene.lights[3] else {
        panic!()
    };
    close_v(s.position, Vec3::new(0.0, 5.0, 3.0), "spot position");
    close_v(
        s.frame.n,
        Vec3::new(0.0, -5.0, -3.0).normalize(),
        "spot points along its +z",
    );
    // Defaults: cutoff 20°, beam width 3/4 of it, intensity 1.
    close(s.cutoff, 20f32.to_radians(), "cutoff");
    close(s.beam_width, 15f32.to_radians(), "beam");
    assert_eq!(s.intensity, Rgb::ONE);
    let Light::Spot(s) = &scene.lights[4] else {
        panic!()
    };
    close_v(s.frame.n, Vec3::Z, "default spot direction");
    close(s.cutoff, 32f32.to_radians(), "cutoff");
    close(s.beam_width, 26f32.to_radians(), "beam");
    // A uniform <spectrum> on an emitter is Mitsuba's equal-energy white in RGB (X = Y = Z):
    // Mitsuba 3.9.1 gives (3.61438, 2.84487, 2.72675) for a value of 3.
    close_v(
        s.intensity,
        Vec3::new(3.614_38, 2.844_87, 2.726_75) * 20.0,
        "spectrum intensity",
    );
    let Light::Area(a) = &scene.lights[5] else {
        panic!()
    };
    assert_eq!((a.object, &a.radiance), (0, &Rgb::splat(12.0).into()));
    assert_eq!(scene.objects[0].emission, Some(Rgb::splat(12.0).into()));
    let Light::Area(a) = &scene.lights[6] else {
        panic!()
    };
    assert_eq!((a.object, &a.radiance), (1, &Rgb::ONE.into()));
    assert_eq!(scene.objects[1].emission, Some(Rgb::ONE.into()));
}

#[test]
fn emitters_outside_the_subset_are_rejected() {
    let text = scene_xml(r#"<emitter type="sunsky"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "sunsky",
        0,
        "scene/emitter",
        &["not supported", "envmap"],
    );
    let text = scene_xml(r#"<emitter type="directionalarea"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "directionalarea",
        0,
        "scene/emitter",
        &["not supported"],
    );
    let text = scene_xml(r#"<emitter type="area"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<emitter",
        0,
        "scene/emitter",
        &["outside a <shape> needs an `id`", "<ref>"],
    );
    let text = scene_xml(
        r#"<emitter type="spot">
            <float name="cutoff_angle" value="10"/>
            <float name="beam_width" value="15"/>
        </emitter>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"15\"",
        1,
        "scene/emitter/float[@name='beam_width']",
        &["cutoff_angle"],
    );
    let text = scene_xml(
        r#"<emitter type="point">
            <point name="position" value="0, 1, 0"/>
            <transform name="to_world"><translate y="1"/></transform>
        </emitter>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<transform",
        0,
        "scene/emitter/transform[@name='to_world']",
        &["not both"],
    );
}

// ---------------------------------------------------------------------------------------------
// Integrator, defaults and parameters
// ---------------------------------------------------------------------------------------------

#[test]
fn max_depth_maps_to_both_limits() {
    let with = |d: &str| {
        load_body(&format!(
            r#"<integrator type="ptracer"><integer name="max_depth" value="{d}"/></integrator>"#
        ))
        .settings
    };
    let s = with("8");
    assert_eq!((s.max_depth, s.max_photon_bounces), (7, 7));
    let s = with("2");
    assert_eq!((s.max_depth, s.max_photon_bounces), (1, 1));
    let s = with("-1");
    assert_eq!((s.max_depth, s.max_photon_bounces), (64, 64));
    // Without an integrator Mitsuba's path tracers are unbounded.
    let s = load_body("").settings;
    assert_eq!((s.max_depth, s.max_photon_bounces), (64, 64));
    let s = load_body(r#"<integrator type="path"/>"#).settings;
    assert_eq!((s.max_depth, s.max_photon_bounces), (64, 64));

    // 1: only the emitters seen directly (no scattering); 0: nothing at all.
    let s = with("1");
    assert_eq!(
        (s.max_depth, s.max_photon_bounces, s.no_radiance),
        (0, 0, false)
    );
    let s = with("0");
    assert_eq!(
        (s.max_depth, s.max_photon_bounces, s.no_radiance),
        (0, 0, true)
    );
    assert!(!with("2").no_radiance);
}

#[test]
fn defaults_are_substituted_into_later_attributes() {
    let text = r#"<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="s" value="0.5"/>
    <default name="spp" value="99"/>
    <sensor type="perspective">
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    </sensor>
    <shape type="sphere">
        <float name="radius" value="$s"/>
        <point name="center" value="$s, 1$s, -$s"/>
        <bsdf type="$name"/>
    </shape>
    <default name="name" value="dielectric"/>
</scene>"#;
    // `$name` is used before its <default>: an error at its `$`.
    let e = fail(text);
    assert_error(
        &e,
        text,
        "$name",
        0,
        "scene/shape/bsdf",
        &["undefined parameter `$name`"],
    );

    let text = text.replace("$name", "diffuse");
    let scene = load(&text);
    // The first definition wins; `$s` does not eat the start of `$spp`.
    assert_eq!(scene.settings.samples_per_pixel, 16);
    let (c, r) = sphere(&scene, 0);
    assert_eq!(r, 0.5);
    close_v(c, Vec3::new(0.5, 10.5, -0.5), "substituted centre");
}

#[test]
fn the_shipped_reference_scenes_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference");
    for name in [
        "glass_sphere.xml",
        "cornell_caustic.xml",
        "mirror_and_glass.xml",
    ] {
        let path = dir.join(name);
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let scene = caustic::io::scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        // Every shape and every emitter of the file is in the scene.
        assert_eq!(
            scene.objects.len(),
            text.matches("<shape ").count(),
            "{name}"
        );
        assert_eq!(
            scene.lights.len(),
            text.matches("<emitter ").count(),
            "{name}"
        );
        assert_eq!(scene.settings.integrator, Integrator::Progressive, "{name}");
    }
}

#[test]
fn the_command_line_renders_an_xml_scene() {
    let (dir, scene) = scratch_with(
        "cli",
        "tiny.xml",
        scene_xml(
            r#"<sensor type="perspective">
                <float name="fov" value="40"/>
                <transform name="to_world"><lookat origin="0, 3, 6" target="0, 0, 0"/></transform>
                <film type="hdrfilm">
                    <integer name="width" value="16"/><integer name="height" value="12"/>
                </film>
                <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
            </sensor>
            <integrator type="ptracer"><integer name="max_depth" value="6"/></integrator>
            <emitter type="point"><point name="position" value="0, 5, 0"/><float name="intensity" value="20"/></emitter>
            <shape type="rectangle"><transform name="to_world"><scale value="5"/><rotate x="1" angle="-90"/></transform></shape>
            <shape type="sphere"><point name="center" value="0, 1, 0"/><bsdf type="dielectric"/></shape>"#,
        ),
    );
    let output = dir.join("out.png");
    crate::support::caustic_succeeds(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--photons",
        "2000",
        "--threads",
        "1",
    ]);
    assert!(output.exists());
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

#[test]
fn unknown_elements_are_errors_at_their_position() {
    let text = scene_xml(
        r#"<shape type="sphere"/>
<shpe type="sphere"/>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<shpe",
        0,
        "scene/shpe",
        &["unknown element <shpe>", "`shape`"],
    );
    assert_eq!(e.file, PathBuf::from("test.xml"));

    let text = scene_xml(r#"<shape type="sphere"><bdsf type="diffuse"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<bdsf",
        0,
        "scene/shape/bdsf",
        &["unknown element <bdsf>", "`bsdf`"],
    );

    let text = scene_xml(r#"<shape type="sphere"><texture type="bitmap"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<texture",
        0,
        "scene/shape/texture",
        &["a <texture> cannot appear inside", "needs a `name`"],
    );
}

#[test]
fn unknown_plugin_types_are_errors_at_the_type() {
    let text = scene_xml(r#"<shape type="sphere"><bsdf type="hair"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "hair",
        0,
        "scene/shape/bsdf",
        &["\"hair\" is not supported"],
    );

    let text = scene_xml(r#"<shape type="spere"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "spere",
        0,
        "scene/shape",
        &["unknown shape type", "`sphere`"],
    );

    let text = scene_xml(r#"<integrator type="depth"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "depth\"",
        0,
        "scene/integrator",
        &["\"depth\" is not supported", "\"aov\" integrator"],
    );
}

#[test]
fn unknown_parameters_are_errors_at_their_element() {
    let text = scene_xml(
        r#"<shape type="sphere"/>
<shape type="sphere">
    <bsdf type="dielectric">
        <float name="int_iro" value="1.5"/>
    </bsdf>
</shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<float name=\"int_iro\"",
        0,
        "scene/shape[2]/bsdf/float[@name='int_iro']",
        &["unknown parameter `int_iro`", "did you mean `int_ior`"],
    );
}

#[test]
fn bad_values_are_errors_at_the_value() {
    let text = scene_xml(
        r#"<shape type="sphere"/>
<shape type="sphere">
    <bsdf type="dielectric">
        <float name="int_ior" value="1.5x"/>
    </bsdf>
</shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "1.5x",
        0,
        "scene/shape[2]/bsdf/float[@name='int_ior']",
        &["finite number", "\"1.5x\""],
    );

    let text = scene_xml(
        r#"<shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 1.5, 0"/></bsdf></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "0.5, 1.5",
        0,
        "scene/shape/bsdf/rgb[@name='reflectance']",
        &["[0, 1]"],
    );

    let text = scene_xml(r#"<shape type="sphere"><float name="radius" value="-1"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "-1",
        0,
        "scene/shape/float[@name='radius']",
        &["greater than 0"],
    );

    let text = scene_xml(r#"<shape type="sphere"><rgb name="radius" value="1"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<rgb",
        0,
        "scene/shape/rgb[@name='radius']",
        &["must be a <float>"],
    );

    let text =
        scene_xml(r#"<shape type="sphere"><boolean name="flip_normals" value="yes"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "yes",
        0,
        "scene/shape/boolean[@name='flip_normals']",
        &["\"true\" or \"false\""],
    );

    let text = scene_xml(r#"<shape type="sphere"><point name="center" x="1" y="2"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<point",
        0,
        "scene/shape/point[@name='center']",
        &["`z` is missing"],
    );
}

#[test]
fn structural_errors_name_the_element() {
    // A property given twice.
    let text = scene_xml(
        r#"<shape type="sphere"><float name="radius" value="1"/>
<float name="radius" value="2"/></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<float name=\"radius\" value=\"2\"",
        0,
        "scene/shape/float[@name='radius']",
        &["given twice", "line 3"],
    );

    // An attribute an element does not take.
    let text = scene_xml(r#"<shape type="sphere" colour="red"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "colour",
        0,
        "scene/shape",
        &["unexpected attribute `colour`"],
    );

    // Mitsuba 0.6's rotate axis spelling.
    let text = scene_xml(
        r#"<shape type="cube"><transform name="to_world"><rotate axis="0 1 0" angle="4"/></transform></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "axis",
        0,
        "scene/shape/transform[@name='to_world']/rotate",
        &["no `axis` attribute"],
    );

    // Text where Mitsuba takes attributes.
    let text = scene_xml(r#"<shape type="sphere">  radius 2 </shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "radius 2",
        0,
        "scene/shape",
        &["unexpected text"],
    );

    // A second BSDF.
    let text =
        scene_xml(r#"<shape type="sphere"><bsdf type="diffuse"/><bsdf type="conductor"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<bsdf type=\"conductor\"",
        0,
        "scene/shape/bsdf[2]",
        &["more than one <bsdf>"],
    );

    // flip_normals on a closed shape.
    let text =
        scene_xml(r#"<shape type="sphere"><boolean name="flip_normals" value="true"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "true",
        0,
        "scene/shape/boolean[@name='flip_normals']",
        &["flip_normals"],
    );

    // A stretched sphere.
    let text = scene_xml(
        r#"<shape type="sphere"><transform name="to_world"><scale x="2"/></transform></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<transform",
        0,
        "scene/shape/transform[@name='to_world']",
        &["ellipsoids"],
    );

    // A dielectric tint that would create light.
    let text = scene_xml(
        r#"<shape type="sphere"><bsdf type="dielectric"><rgb name="specular_transmittance" value="1.5, 1, 0.2"/></bsdf></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "1.5, 1",
        0,
        "scene/shape/bsdf/rgb[@name='specular_transmittance']",
        &["specular_transmittance", "[0, 1]"],
    );

    // No camera.
    let text = "<scene version=\"3.0.0\">\n  <shape type=\"sphere\"/>\n</scene>";
    let e = fail(text);
    assert_error(&e, text, "<scene", 0, "scene", &["no <sensor"]);

    // Not a version.
    let text = "<scene version=\"3.0\"><sensor type=\"perspective\"/></scene>";
    let e = fail(text);
    assert_error(&e, text, "3.0\"", 0, "scene", &["three numbers"]);
}

#[test]
fn an_area_emitter_defined_at_the_top_lights_the_one_shape_that_refers_to_it() {
    // As Mitsuba's Cornell boxes write their light.
    let scene = load_body(
        r#"<emitter type="area" id="lamp"><rgb name="radiance" value="5, 4, 3"/></emitter>
        <shape type="rectangle"><ref id="lamp"/></shape>
        <shape type="sphere"/>"#,
    );
    assert_eq!(scene.lights.len(), 1);
    let Light::Area(a) = &scene.lights[0] else {
        panic!()
    };
    assert_eq!(a.object, 0);
    assert_eq!(
        scene.objects[0].emission,
        Some(Rgb::new(5.0, 4.0, 3.0).into())
    );
    assert_eq!(scene.objects[1].emission, None);

    // Two shapes cannot share one: Mitsuba attaches an area emitter to one shape.
    let text = scene_xml(
        r#"<emitter type="area" id="lamp"/>
        <shape type="rectangle"><ref id="lamp"/></shape>
        <shape type="disk"><ref id="lamp"/></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<shape type=\"disk\"><ref",
        19,
        "scene/shape[2]/ref",
        &["already belongs to the shape", "line 4"],
    );

    // One that no shape names lights nothing: an error, not silence.
    let text = scene_xml(r#"<emitter type="area" id="lamp"/><shape type="sphere"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<emitter",
        0,
        "scene/emitter[@id='lamp']",
        &["lights no shape"],
    );
}

#[test]
fn a_spot_light_projects_its_texture_across_its_beam() {
    // Mitsuba's `texture`: u along the spot's local x, v along its y, the image spanning the
    // square the cutoff cone is inscribed in; it multiplies the intensity.
    let scene = load_body(
        r#"<emitter type="spot">
            <rgb name="intensity" value="10"/>
            <float name="cutoff_angle" value="30"/>
            <float name="beam_width" value="30"/>
            <texture name="texture" type="checkerboard">
                <rgb name="color0" value="0.25"/>
                <rgb name="color1" value="1"/>
                <transform name="to_uv"><scale x="2" y="1"/></transform>
            </texture>
        </emitter>"#,
    );
    let Light::Spot(spot) = &scene.lights[0] else {
        panic!("{:?}", scene.lights)
    };
    let toward = |x: f32| Vec3::new(x, 0.05, 1.0).normalize();
    // Local +x (u > ½) is the second square of the scaled checkerboard.
    assert_eq!(spot.emitted(toward(0.2)), Rgb::splat(10.0));
    assert_eq!(spot.emitted(toward(-0.2)), Rgb::splat(2.5));

    // A constant is not a projected texture (Mitsuba requires one that varies).
    let text = scene_xml(r#"<emitter type="spot"><rgb name="texture" value="0.5"/></emitter>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "0.5",
        0,
        "scene/emitter/rgb[@name='texture']",
        &["must be a <texture>"],
    );
}

#[test]
fn a_mitsuba_0_x_scene_has_its_camel_case_names_upgraded() {
    // Mitsuba 3's parser reads files older than 2.0.0 with every `name` in snake_case, except
    // the parameters of <default>.
    let text = r#"<scene version="0.6.0">
    <default name="maxBounces" value="6"/>
    <integrator type="path"><integer name="maxDepth" value="$maxBounces"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="30"/><string name="fovAxis" value="y"/>
        <transform name="toWorld"><translate z="-5"/></transform>
    </sensor>
    <shape type="sphere"><bsdf type="dielectric"><float name="intIOR" value="1.33"/></bsdf></shape>
</scene>"#;
    let loaded = caustic::io::scene::mitsuba::parse_with(
        text.to_string(),
        Path::new("old.xml"),
        &caustic::io::scene::LoadOptions::default(),
    )
    .unwrap();
    let scene = &loaded.scene;
    assert_eq!(scene.settings.max_depth, 5);
    let Material::Dielectric(d) = material_of(scene, 0) else {
        panic!("{:?}", material_of(scene, 0))
    };
    assert_eq!(d.int_ior, 1.33);
    let w = &loaded.warnings[0];
    assert_eq!(w.line, 1);
    assert!(w.message.contains("Mitsuba 0.6.0 scene"), "{}", w.message);

    // A name Mitsuba 3 no longer has is still an error, under its upgraded name.
    let text = r#"<scene version="0.5.0">
    <sensor type="perspective"><float name="fov" value="30"/></sensor>
    <shape type="sphere"><bsdf type="diffuse"><rgb name="diffuseReflectance" value="0.5"/></bsdf></shape>
</scene>"#;
    let e = fail(text);
    assert_error(
        &e,
        text,
        "<rgb",
        0,
        "scene/shape/bsdf/rgb[@name='diffuseReflectance']",
        &["`diffuse_reflectance`"],
    );
}

#[test]
fn reference_errors() {
    let text = scene_xml(
        r#"<bsdf type="diffuse" id="white"/>
<shape type="sphere"><ref id="whit"/></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "whit\"",
        0,
        "scene/shape/ref",
        &["no object has the id \"whit\"", "did you mean `white`"],
    );

    let text = scene_xml(
        r#"<bsdf type="diffuse" id="a"/>
<bsdf type="conductor" id="a"/>"#,
    );
    let e = fail(&text);
    let second = "<bsdf type=\"conductor\" id=\"";
    assert_error(
        &e,
        &text,
        second,
        second.len(),
        "scene/bsdf[@id='a']",
        &["duplicate id \"a\"", "line 3, column 1"],
    );

    let text = scene_xml(r#"<bsdf type="twosided" id="loop"><ref id="loop"/></bsdf>"#);
    let e = fail(&text);
    assert!(e.message.contains("refers to itself"), "{e}");
}

#[test]
fn malformed_xml_is_an_error_at_its_position() {
    let text = "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n</scene>\n";
    let e = fail(text);
    assert_eq!((e.line, e.field.as_str()), (3, "-"), "{e}");
    assert!(e.message.contains("not well-formed XML"), "{e}");
}

#[test]
fn load_scene_dispatches_on_the_extension() {
    let text = scene_xml(r#"<shape type="sphere"/>"#);
    let (dir, path) = scratch_with("dispatch", "scene.XML", text);
    let scene = caustic::io::scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.objects.len(), 1);
    let path = crate::support::write_in(&dir, "bad.xml", scene_xml(r#"<shape type="spere"/>"#));
    let e = caustic::io::scene::load_scene(&path).err().unwrap();
    assert!(
        e.to_string()
            .starts_with(&format!("{}:3:14:", path.display())),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------------
// Scenes over several files: includes, search paths, aliases, parameters
// ---------------------------------------------------------------------------------------------

/// Writes `files` (relative path, contents) into a fresh scratch folder and returns it.
fn files(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = scratch(name);
    for (path, text) in files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

const SENSOR: &str = r#"<sensor type="perspective"><float name="fov" value="45"/></sensor>"#;

#[track_caller]
fn load_file(
    path: &Path,
    defines: &[&str],
) -> Result<caustic::io::scene::Loaded, caustic::io::scene::LoadError> {
    let mut options = caustic::io::scene::LoadOptions::default();
    for d in defines {
        options.define(d).unwrap();
    }
    caustic::io::scene::load_scene_with(path, &options)
}

#[track_caller]
fn scene_error(path: &Path, defines: &[&str]) -> SceneError {
    match load_file(path, defines) {
        Err(caustic::io::scene::LoadError::Scene(e)) => e,
        Err(other) => panic!("not a scene error: {other}"),
        Ok(_) => panic!("{} loaded", path.display()),
    }
}

#[test]
fn includes_splice_scenes_and_objects_in_place() {
    let dir = files(
        "include",
        &[
            (
                "main.xml",
                &format!(
                    r#"<scene version="3.0.0">
    {SENSOR}
    <include filename="parts/lights.xml"/>
    <shape type="sphere">
        <include filename="parts/glass.xml"/>
    </shape>
    <shape type="sphere"><ref id="white"/></shape>
</scene>"#
                ),
            ),
            // Relative names in an included file start at its own folder.
            (
                "parts/lights.xml",
                r#"<scene version="3.0.0">
    <emitter type="point"><point name="position" value="0, 4, 0"/></emitter>
    <include filename="more/white.xml"/>
</scene>"#,
            ),
            (
                "parts/more/white.xml",
                r#"<scene version="3.0.0"><bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.9"/></bsdf></scene>"#,
            ),
            // A file whose root is one object stands for that object.
            (
                "parts/glass.xml",
                r#"<bsdf version="3.0.0" type="dielectric"><float name="int_ior" value="1.33"/></bsdf>"#,
            ),
        ],
    );
    let loaded = load_file(&dir.join("main.xml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let scene = loaded.scene;
    assert_eq!(scene.lights.len(), 1);
    assert_eq!(scene.objects.len(), 2);
    match material_of(&scene, 0) {
        Material::Dielectric(d) => close(d.int_ior, 1.33, "included bsdf"),
        other => panic!("{other:?}"),
    }
    match material_of(&scene, 1) {
        Material::Diffuse(d) => assert_eq!(d.reflectance, Rgb::splat(0.9).into()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn errors_in_included_files_name_that_file_and_where_it_was_included() {
    let dir = files(
        "include-errors",
        &[
            (
                "main.xml",
                &format!(
                    "<scene version=\"3.0.0\">\n{SENSOR}\n  <include filename=\"bad.xml\"/>\n</scene>"
                ),
            ),
            (
                "bad.xml",
                "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <float name=\"radius\" value=\"-1\"/>\n  </shape>\n</scene>",
            ),
        ],
    );
    let e = scene_error(&dir.join("main.xml"), &[]);
    assert_eq!(e.file, dir.join("bad.xml"));
    assert_eq!((e.line, e.column), (3, 33), "{e}");
    assert_eq!(e.field, "scene/shape/float[@name='radius']");
    assert!(e.message.contains("greater than 0"), "{e}");
    assert!(
        e.message.contains(&format!(
            "included at {}:3:3",
            dir.join("main.xml").display()
        )),
        "{e}"
    );

    // A missing file: at the include's file name.
    let dir = files(
        "include-missing",
        &[(
            "main.xml",
            "<scene version=\"3.0.0\">\n<include filename=\"nowhere.xml\"/>\n</scene>",
        )],
    );
    let e = scene_error(&dir.join("main.xml"), &[]);
    assert_eq!((e.line, e.column), (2, 20), "{e}");
    assert!(e.message.contains("nowhere.xml: no such file"), "{e}");
}

#[test]
fn includes_that_loop_or_nest_too_deep_are_refused() {
    let dir = files(
        "include-loop",
        &[
            (
                "a.xml",
                "<scene version=\"3.0.0\">\n<include filename=\"b.xml\"/>\n</scene>",
            ),
            (
                "b.xml",
                "<scene version=\"3.0.0\">\n\n<include filename=\"a.xml\"/>\n</scene>",
            ),
        ],
    );
    let e = scene_error(&dir.join("a.xml"), &[]);
    assert_eq!(e.file, dir.join("b.xml"));
    assert_eq!((e.line, e.column), (3, 20), "{e}");
    assert!(
        e.message
            .contains("includes itself (a.xml → b.xml → a.xml)"),
        "{e}"
    );

    // A chain of 20 files, each including the next.
    let chain: Vec<(String, String)> = (0..20)
        .map(|i| {
            (
                format!("f{i}.xml"),
                format!(
                    "<scene version=\"3.0.0\"><include filename=\"f{}.xml\"/></scene>",
                    i + 1
                ),
            )
        })
        .chain(std::iter::once((
            "f20.xml".to_string(),
            "<scene version=\"3.0.0\"/>".to_string(),
        )))
        .collect();
    let refs: Vec<(&str, &str)> = chain
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let dir = files("include-deep", &refs);
    let e = scene_error(&dir.join("f0.xml"), &[]);
    assert!(e.message.contains("nested more than 15 deep"), "{e}");
    assert_eq!(e.file, dir.join("f15.xml"), "{e}");
}

#[test]
fn search_paths_find_meshes_and_includes() {
    let dir = files(
        "paths",
        &[
            (
                "scenes/main.xml",
                &format!(
                    r#"<scene version="3.0.0">
    <path value="../assets"/>
    <path value="../assets/meshes"/>
    {SENSOR}
    <include filename="fragment.xml"/>
    <shape type="obj"><string name="filename" value="tri.obj"/></shape>
</scene>"#
                ),
            ),
            (
                "assets/fragment.xml",
                r#"<scene version="3.0.0"><shape type="sphere"/></scene>"#,
            ),
            (
                "assets/meshes/tri.obj",
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            ),
        ],
    );
    let scene = load_file(&dir.join("scenes/main.xml"), &[])
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    assert_eq!(scene.objects.len(), 2);
    assert!(matches!(scene.objects[1].shape, Shape::Mesh(_)));

    // A folder that does not exist, and a <path> out of place.
    let text = scene_xml(r#"<path value="no/such/folder"/>"#);
    let e = fail(&text);
    assert_error(&e, &text, "no/such", 0, "scene/path", &["not a folder"]);
    let text = scene_xml(r#"<shape type="sphere"><path value="."/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<path",
        0,
        "scene/shape/path",
        &["child of the file's root"],
    );
    // A mesh found nowhere says where it was looked for.
    let text = scene_xml(r#"<shape type="ply"><string name="filename" value="gone.ply"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "gone.ply",
        0,
        "scene/shape/string[@name='filename']",
        &["gone.ply: no such file (looked for"],
    );
}

#[test]
fn aliases_name_an_object_a_second_time() {
    let scene = load_body(
        r#"<bsdf type="conductor" id="metal"/>
        <alias id="metal" as="mirror"/>
        <shape type="sphere"><ref id="mirror"/></shape>
        <shape type="sphere"><ref id="metal"/></shape>"#,
    );
    assert_eq!(scene.objects[0].material, scene.objects[1].material);
    assert!(matches!(material_of(&scene, 0), Material::Conductor(_)));

    let text = scene_xml(r#"<alias id="nothing" as="x"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "nothing",
        0,
        "scene/alias",
        &["no object defined before it"],
    );
    let text = scene_xml(
        r#"<bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="b"/><alias id="a" as="b"/>"#,
    );
    let e = fail(&text);
    assert_error(&e, &text, "as=\"b\"", 4, "scene/alias", &["already the id"]);
    let text = scene_xml(r#"<alias id="a"/>"#);
    let e = fail(&text);
    assert_error(&e, &text, "<alias", 0, "scene/alias", &["missing its `as`"]);
}

#[test]
fn command_line_parameters_override_defaults() {
    let dir = files(
        "defines",
        &[(
            "scene.xml",
            r#"<scene version="3.0.0">
    <default name="spp" value="4"/>
    <sensor type="perspective">
        <float name="fov" value="$fov"/>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    </sensor>
    <shape type="sphere"><float name="radius" value="$r"/></shape>
    <shape type="ply"><string name="filename" value="\$r.ply"/></shape>
</scene>"#,
        )],
    );
    let path = dir.join("scene.xml");
    // `$fov` and `$r` have no <default>: the error is at the first one and names -D.
    let e = scene_error(&path, &[]);
    assert_eq!((e.line, e.column), (4, 34), "{e}");
    assert!(e.message.contains("`-D fov=...`"), "{e}");
    // `\$` is a dollar sign itself, not a parameter.
    let e = scene_error(&path, &["fov=30", "r=2"]);
    assert!(e.message.contains("$r.ply: no such file"), "{e}");

    let dir = files(
        "defines-ok",
        &[(
            "scene.xml",
            r#"<scene version="3.0.0">
    <default name="spp" value="4"/>
    <default name="spp" value="9"/>
    <sensor type="perspective">
        <float name="fov" value="$fov"/>
        <sampler type="stratified"><integer name="sample_count" value="$spp"/></sampler>
    </sensor>
    <shape type="sphere"><float name="radius" value="$r"/></shape>
</scene>"#,
        )],
    );
    let path = dir.join("scene.xml");
    let loaded = load_file(&path, &["fov=30", "r=2", "unused=1"]).unwrap();
    // The first <default> wins; -D overrides it.
    assert_eq!(loaded.scene.settings.samples_per_pixel, 4);
    assert_eq!(sphere(&loaded.scene, 0).1, 2.0);
    assert!(
        loaded.warnings.iter().any(|w| w
            .message
            .contains("-D unused=... is given, but the scene has no $unused")),
        "{:?}",
        loaded.warnings
    );
    let loaded = load_file(&path, &["fov=30", "r=2", "spp=16"]).unwrap();
    assert_eq!(loaded.scene.settings.samples_per_pixel, 16);
    assert_eq!(
        loaded.scene.camera.fov_y_degrees(),
        camera_with("30", None, 768, 576).camera.fov_y_degrees()
    );

    // Malformed -D arguments.
    let mut o = caustic::io::scene::LoadOptions::default();
    assert!(o.define("spp").unwrap_err().contains("name=value"));
    assert!(o.define("s-p=1").unwrap_err().contains("letters, digits"));
    o.define("a=1").unwrap();
    assert!(o.define("a=2").unwrap_err().contains("twice"));
    // A TOML scene has no parameters.
    let toml = crate::support::write_in(
        &dir,
        "scene.toml",
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n",
    );
    let e = scene_error(&toml, &["a=1"]);
    assert!(e.message.contains("Mitsuba scenes"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Meshes: serialized, normals, instancing
// ---------------------------------------------------------------------------------------------

fn suite_mesh(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/mitsuba_scenes/meshes")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn serialized_meshes_take_their_index_and_normal_flags() {
    let file = suite_mesh("ball_and_tile.serialized");
    let scene = load_body(&format!(
        r#"<shape type="serialized"><string name="filename" value="{file}"/></shape>
        <shape type="serialized">
            <string name="filename" value="{file}"/>
            <integer name="shape_index" value="1"/>
            <boolean name="flip_normals" value="true"/>
        </shape>
        <shape type="serialized">
            <string name="filename" value="{file}"/>
            <boolean name="face_normals" value="true"/>
        </shape>"#
    ));
    let mesh = |i: usize| match &scene.objects[i].shape {
        Shape::Mesh(m) => m.clone(),
        other => panic!("{other:?}"),
    };
    // No normals in the file: smooth ones, computed.
    assert_eq!(mesh(0).triangle_count(), 512);
    let n = mesh(0).normals().unwrap().to_vec();
    for (p, n) in mesh(0).positions().iter().zip(&n) {
        assert!(p.dot(*n) > 0.999, "{p} {n}");
    }
    // The tile, flipped: its file normals are negated and it faces -z.
    assert_eq!(mesh(1).triangle_count(), 2);
    assert_eq!(mesh(1).normals().unwrap(), &[-Vec3::Z; 4]);
    close_v(
        normal_seen(&scene.objects[1].shape, Vec3::new(0.2, 0.1, 3.0), -Vec3::Z),
        -Vec3::Z,
        "flipped tile",
    );
    assert!(mesh(2).normals().is_none());

    let text = scene_xml(&format!(
        r#"<shape type="serialized"><string name="filename" value="{file}"/><integer name="shape_index" value="2"/></shape>"#
    ));
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "value=\"/",
        7,
        "scene/shape/string[@name='filename']",
        &["out of range: the file has 2 meshes"],
    );
}

#[test]
fn obj_meshes_without_normals_get_mitsubas_smooth_ones() {
    let dir = files(
        "smooth",
        &[(
            "pyramid.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
        )],
    );
    let text =
        scene_xml(r#"<shape type="obj"><string name="filename" value="pyramid.obj"/></shape>"#);
    let scene = parse(&text, &dir.join("s.xml")).unwrap();
    let Shape::Mesh(m) = &scene.objects[0].shape else {
        panic!()
    };
    let n = m.normals().unwrap();
    // The corner at the origin: three right angles of faces with normals -x, -y, -z.
    close_v(n[0], -Vec3::ONE.normalize(), "corner normal");
    let expected = caustic::geometry::shape::angle_weighted_normals(m.positions(), m.indices());
    for (a, b) in n.iter().zip(&expected) {
        close_v(*a, *b, "computed normal");
    }
}

#[test]
fn instances_share_their_shapegroup() {
    let scene = load_body(
        r#"<shape type="shapegroup" id="pair">
            <shape type="sphere"><float name="radius" value="0.5"/></shape>
            <shape type="cube">
                <transform name="to_world"><scale value="0.25"/><translate x="2"/></transform>
                <bsdf type="conductor"/>
            </shape>
        </shape>
        <shape type="instance">
            <ref id="pair"/>
            <transform name="to_world"><translate y="10"/></transform>
        </shape>
        <shape type="instance">
            <ref id="pair"/>
            <transform name="to_world"><scale x="2"/><translate y="-10"/></transform>
        </shape>"#,
    );
    // Two instances of two shapes; the group itself renders nothing.
    assert_eq!(scene.objects.len(), 4);
    let inst = |i: usize| match &scene.objects[i].shape {
        Shape::Instance(x) => x.clone(),
        other => panic!("{other:?}"),
    };
    assert!(std::sync::Arc::ptr_eq(&inst(0).shape, &inst(2).shape));
    assert!(matches!(material_of(&scene, 1), Material::Conductor(_)));
    // The sphere of the first instance is at y = 10, radius 0.5.
    let h = scene.objects[0]
        .shape
        .intersect(
            &Ray::new(Vec3::new(0.0, 10.0, 5.0), -Vec3::Z),
            f32::INFINITY,
        )
        .unwrap();
    close(h.t, 4.5, "instance hit");
    close_v(h.normal, Vec3::Z, "instance normal");
    // The second is stretched along x into an ellipsoid: hit at x = 1 with normal +x.
    let h = scene.objects[2]
        .shape
        .intersect(
            &Ray::new(Vec3::new(5.0, -10.0, 0.0), -Vec3::X),
            f32::INFINITY,
        )
        .unwrap();
    close(h.t, 4.0, "stretched hit");
    close_v(h.normal, Vec3::X, "stretched normal");
    assert!(scene.objects[2].shape.is_closed());

    let text = scene_xml(r#"<shape type="instance"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<shape",
        0,
        "scene/shape",
        &["needs the shapegroup"],
    );
    let text =
        scene_xml(r#"<shape type="sphere" id="s"/><shape type="instance"><ref id="s"/></shape>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<ref",
        0,
        "scene/shape[2]/ref",
        &["not a \"sphere\""],
    );
    let text = scene_xml(
        r#"<shape type="shapegroup"><shape type="sphere"><emitter type="area"/></shape></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<emitter",
        0,
        "scene/shape/shape/emitter",
        &["cannot emit"],
    );
    let text = scene_xml(
        r#"<shape type="shapegroup"><shape type="shapegroup"><shape type="sphere"/></shape></shape>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<shape type=\"shapegroup\"><shape",
        25,
        "scene/shape/shape",
        &["nested instancing"],
    );
}

// ---------------------------------------------------------------------------------------------
// Sensors, films, filters, integrators, warnings
// ---------------------------------------------------------------------------------------------

#[test]
fn orthographic_and_thin_lens_sensors() {
    use caustic::camera::Projection;
    let scene = load_body(
        r#"<sensor type="orthographic">
            <transform name="to_world"><scale value="3"/><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
            <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="20"/></film>
        </sensor>"#,
    );
    // x spans [-1, 1] and y [-1/a, 1/a] of the camera's plane, times the scale: 6 × 3.
    assert_eq!(
        scene.camera.projection,
        Projection::Orthographic { half_height: 1.5 }
    );
    let rays = scene.camera.rays();
    let corner = rays.ray(0.0, 0.0, (0.5, 0.5));
    close_v(corner.dir, -Vec3::Z, "parallel");
    close(corner.origin.x.abs(), 3.0, "half width");
    close(corner.origin.y, 1.5, "half height");

    let scene = load_body(
        r#"<sensor type="thinlens">
            <float name="fov" value="40"/>
            <float name="aperture_radius" value="0.2"/>
            <float name="focus_distance" value="3.5"/>
        </sensor>"#,
    );
    match scene.camera.projection {
        Projection::ThinLens {
            aperture_radius,
            focus_distance,
            ..
        } => assert_eq!((aperture_radius, focus_distance), (0.2, 3.5)),
        other => panic!("{other:?}"),
    }
    // Without focus_distance Mitsuba focuses at the far clipping plane.
    let scene = load_body(
        r#"<sensor type="thinlens"><float name="aperture_radius" value="0"/><float name="far_clip" value="50"/></sensor>"#,
    );
    match scene.camera.projection {
        Projection::ThinLens {
            aperture_radius,
            focus_distance,
            ..
        } => {
            assert!(aperture_radius > 0.0);
            assert_eq!(focus_distance, 50.0);
        }
        other => panic!("{other:?}"),
    }
    // An orthographic sensor has no field of view.
    let text = scene_xml(r#"<sensor type="orthographic"><float name="fov" value="30"/></sensor>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<float",
        0,
        "scene/sensor/float[@name='fov']",
        &["unknown parameter `fov`"],
    );
}

#[test]
fn crop_windows_and_the_near_plane() {
    let scene = load_body(
        r#"<sensor type="perspective">
            <float name="fov" value="60"/>
            <float name="near_clip" value="0.5"/>
            <film type="hdrfilm">
                <integer name="width" value="100"/><integer name="height" value="50"/>
                <integer name="crop_offset_x" value="50"/><integer name="crop_offset_y" value="10"/>
                <integer name="crop_width" value="25"/><integer name="crop_height" value="20"/>
            </film>
        </sensor>"#,
    );
    let c = &scene.camera;
    assert_eq!((c.width, c.height), (25, 20));
    let crop = c.crop.expect("a crop");
    assert_eq!(
        (crop.film_aspect, crop.x, crop.y),
        (2.0, (0.5, 0.75), (0.2, 0.6))
    );
    assert_eq!(c.near_clip, 0.5);
    // The crop's top-left pixel corner is the film's pixel (50, 10).
    let mut full = c.clone();
    full.crop = None;
    full.width = 100;
    full.height = 50;
    let a = c.rays().ray(0.0, 0.0, (0.5, 0.5));
    let b = full.rays().ray(50.0, 10.0, (0.5, 0.5));
    close_v(a.dir, b.dir, "same ray");
    // Rays start on the near plane.
    close(a.origin.dot(Vec3::Z), 0.5, "near plane");

    let text = scene_xml(
        r#"<sensor type="perspective"><film type="hdrfilm">
            <integer name="width" value="10"/><integer name="crop_offset_x" value="8"/>
            <integer name="crop_width" value="4"/>
        </film></sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"4\"",
        1,
        "scene/sensor/film/integer[@name='crop_width']",
        &["runs past the film's width of 10"],
    );
}

#[test]
fn reconstruction_filters_and_their_parameters() {
    use caustic::filter::Filter;
    let filter = |body: &str| {
        load_body(&format!(
            r#"<sensor type="perspective"><film type="hdrfilm">{body}</film></sensor>"#
        ))
        .settings
        .filter
    };
    // Mitsuba's default, without an rfilter (and without a film).
    assert_eq!(filter(""), Filter::Gaussian { stddev: 0.5 });
    assert_eq!(
        load_body("").settings.filter,
        Filter::Gaussian { stddev: 0.5 }
    );
    assert_eq!(filter(r#"<rfilter type="box"/>"#), Filter::Box);
    assert_eq!(
        filter(r#"<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>"#),
        Filter::Tent { radius: 1.5 }
    );
    assert_eq!(
        filter(r#"<rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter>"#),
        Filter::Gaussian { stddev: 0.25 }
    );
    assert_eq!(
        filter(
            r#"<rfilter type="mitchell"><float name="B" value="0.5"/><float name="C" value="0.25"/></rfilter>"#
        ),
        Filter::Mitchell { b: 0.5, c: 0.25 }
    );
    assert_eq!(
        filter(r#"<rfilter type="catmullrom"/>"#),
        Filter::Mitchell { b: 0.0, c: 0.5 }
    );
    assert_eq!(
        filter(r#"<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>"#),
        Filter::Lanczos { lobes: 2 }
    );
    let text = scene_xml(
        r#"<sensor type="perspective"><film type="hdrfilm"><rfilter type="gaussian"><float name="stddev" value="-1"/></rfilter></film></sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"-1\"",
        1,
        "scene/sensor/film/rfilter/float[@name='stddev']",
        &["in (0, 4]"],
    );
    let text = scene_xml(
        r#"<sensor type="perspective"><film type="hdrfilm"><rfilter type="box"><float name="radius" value="1"/></rfilter></film></sensor>"#,
    );
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<float",
        0,
        "scene/sensor/film/rfilter/float[@name='radius']",
        &["unknown parameter `radius`"],
    );
}

#[test]
fn integrators_set_the_settings_they_ask_for() {
    let settings = |body: &str| load_body(body).settings;
    let s = settings("");
    assert_eq!(s.requested_integrator.as_deref(), Some("path"));
    assert_eq!(
        (s.rr_depth, s.hide_emitters, s.direct_only, s.second_moment),
        (5, false, false, false)
    );
    let s = settings(
        r#"<integrator type="volpath">
            <integer name="max_depth" value="8"/>
            <integer name="rr_depth" value="3"/>
            <boolean name="hide_emitters" value="true"/>
        </integrator>"#,
    );
    assert_eq!(s.requested_integrator.as_deref(), Some("volpath"));
    assert_eq!((s.max_depth, s.rr_depth, s.hide_emitters), (7, 3, true));
    assert_eq!(s.integrator, Integrator::Progressive);
    // direct: one bounce of light, as path with max_depth 2.
    let s = settings(
        r#"<integrator type="direct"><boolean name="hide_emitters" value="true"/></integrator>"#,
    );
    assert!(s.direct_only && s.hide_emitters);
    assert_eq!(s.max_depth, 1);
    // moment: the nested integrator, and the second moment asked for.
    let s = settings(
        r#"<integrator type="moment">
            <integrator type="path"><integer name="max_depth" value="4"/></integrator>
        </integrator>"#,
    );
    assert!(s.second_moment);
    assert_eq!(
        (s.requested_integrator.as_deref(), s.max_depth),
        (Some("path"), 3)
    );

    let text = scene_xml(r#"<integrator type="moment"/>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "<integrator",
        0,
        "scene/integrator",
        &["needs the <integrator>"],
    );
    let text =
        scene_xml(r#"<integrator type="path"><integer name="rr_depth" value="0"/></integrator>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "\"0\"",
        1,
        "scene/integrator/integer[@name='rr_depth']",
        &["at least 1"],
    );
}

#[test]
fn approximated_settings_are_warnings_at_their_element() {
    let text = scene_xml(
        r#"<sensor type="perspective">
            <film type="hdrfilm">
                <string name="pixel_format" value="rgba"/>
                <string name="component_format" value="float32"/>
                <string name="file_format" value="rgbe"/>
            </film>
            <sampler type="multijitter"><integer name="seed" value="3"/></sampler>
        </sensor>
        <shape type="sphere"><transform name="to_world"><translate z="-20000"/></transform></shape>"#,
    );
    let loaded = caustic::io::scene::mitsuba::parse_with(
        text.clone(),
        Path::new("w.xml"),
        &caustic::io::scene::LoadOptions::default(),
    )
    .unwrap();
    let find = |needle: &str| {
        loaded
            .warnings
            .iter()
            .find(|w| w.message.contains(needle))
            .unwrap_or_else(|| panic!("no warning with {needle:?}: {:?}", loaded.warnings))
    };
    let w = find("`pixel_format` = \"rgba\"");
    assert_eq!(
        (w.line, w.field.as_str()),
        (
            position_of(&text, "\"rgba\"", 0).0,
            "scene/sensor/film/string[@name='pixel_format']"
        )
    );
    find("`file_format` = \"rgbe\"");
    let w = find("\"multijitter\" sampler");
    assert!(w.message.contains("`seed`"));
    assert_eq!(w.field, "scene/sensor/sampler");
    let w = find("`far_clip` (10000)");
    assert_eq!(w.field, "scene/sensor");
    assert!(
        !loaded
            .warnings
            .iter()
            .any(|w| w.message.contains("component_format"))
    );
    // Each warning prints as one located line.
    for w in &loaded.warnings {
        assert!(!w.to_string().contains('\n'), "{w}");
        assert!(w.to_string().starts_with("w.xml:"), "{w}");
    }
}

// ---------------------------------------------------------------------------------------------
// Limits
// ---------------------------------------------------------------------------------------------

#[test]
fn deep_nesting_is_refused_without_exhausting_the_stack() {
    // Issue 10's file: 200 000 nested shapes (5.8 MB). Run in a thread with a small stack to
    // show no recursion depends on the input's depth.
    let n = 200_000;
    let text = format!(
        "<scene version=\"3.0.0\">{}{}</scene>",
        "<shape type=\"sphere\">".repeat(n),
        "</shape>".repeat(n)
    );
    let e = std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || parse(&text, Path::new("deep.xml")).unwrap_err())
        .unwrap()
        .join()
        .unwrap();
    assert!(
        e.message.contains("nested more than 64 deep, the limit"),
        "{e}"
    );
    assert_eq!(e.line, 1);

    // References that chain two-sided BSDFs deeper than the limit.
    // Defined last first, so that reading the first follows the whole chain.
    let mut body = String::new();
    for i in (1..=80).rev() {
        body.push_str(&format!(
            r#"<bsdf type="twosided" id="b{i}"><ref id="b{}"/></bsdf>"#,
            i - 1
        ));
    }
    body.push_str(r#"<bsdf type="diffuse" id="b0"/>"#);
    let text = scene_xml(&body);
    let e = fail(&text);
    assert!(
        e.message.contains("nest more than 64 deep through <ref>s"),
        "{e}"
    );
}

#[test]
fn the_command_line_refuses_the_nested_file_with_exit_2() {
    let dir = scratch("deep-cli");
    let n = 200_000;
    let path = crate::support::write_in(
        &dir,
        "deep.xml",
        format!(
            "<scene version=\"3.0.0\">{}{}</scene>",
            "<shape type=\"sphere\">".repeat(n),
            "</shape>".repeat(n)
        ),
    );
    let output = dir.join("out.png");
    let out = crate::support::caustic(&[
        "render",
        path.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("deep.xml:1:") && stderr.contains("the limit for a scene"),
        "{stderr}"
    );
    assert!(!dir.join("out.png").exists());
}

#[test]
#[ignore = "builds a million elements (a few hundred MB): cargo test --test integration mitsuba_xml::element_count -- --ignored"]
fn element_count_limit() {
    let shapes = "<shape type=\"sphere\"/>".repeat(1000);
    let dir = files(
        "elements",
        &[(
            "part.xml",
            &format!("<scene version=\"3.0.0\">{shapes}</scene>"),
        )],
    );
    let includes = "<include filename=\"part.xml\"/>".repeat(1001);
    crate::support::write_in(
        &dir,
        "main.xml",
        format!("<scene version=\"3.0.0\">{includes}</scene>"),
    );
    let e = scene_error(&dir.join("main.xml"), &[]);
    assert!(e.message.contains("more than 1000000 elements"), "{e}");
}

// Top-level samplers, films and filters; max_depth 0 and 1; the aov integrator (issue 18)

/// Loads `text` with its warnings.
#[track_caller]
fn load_with_warnings(text: &str) -> caustic::io::scene::Loaded {
    caustic::io::scene::mitsuba::parse_with(
        text.to_string(),
        Path::new("test.xml"),
        &caustic::io::scene::LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_top_level_sampler_film_and_filter_are_the_sensors_by_reference() {
    // As six of Mitsuba's documentation scenes write it.
    let text = r#"<scene version="3.0.0">
    <sampler type="stratified" id="s"><integer name="sample_count" value="10"/></sampler>
    <rfilter type="tent" id="f"/>
    <film type="hdrfilm" id="film">
        <integer name="width" value="40"/><integer name="height" value="30"/>
        <ref id="f"/>
    </film>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <ref id="s"/>
        <ref id="film"/>
    </sensor>
</scene>
"#;
    let scene = load(text);
    // Stratified rounds 10 up to a square, as Mitsuba does.
    assert_eq!(scene.settings.samples_per_pixel, 16);
    assert_eq!((scene.camera.width, scene.camera.height), (40, 30));
    assert_eq!(
        scene.settings.filter,
        caustic::filter::Filter::Tent { radius: 1.0 }
    );

    // One the sensor does not name is an error (it would be dropped), as is one without an id.
    let text = r#"<scene version="3.0.0">
    <sampler type="independent" id="unused"/>
    <sensor type="perspective"><float name="fov" value="45"/></sensor>
</scene>
"#;
    let e = fail(text);
    assert_error(
        &e,
        text,
        "<sampler",
        0,
        "scene/sampler[@id='unused']",
        &["used by no <sensor>", "<ref>"],
    );
    let text = r#"<scene version="3.0.0">
    <rfilter type="box"/>
    <sensor type="perspective"><float name="fov" value="45"/></sensor>
</scene>
"#;
    let e = fail(text);
    assert_error(
        &e,
        text,
        "<rfilter",
        0,
        "scene/rfilter",
        &["needs an `id`", "<film>"],
    );
    // A sensor cannot take a filter: that is the film's.
    let text = r#"<scene version="3.0.0">
    <rfilter type="box" id="f"/>
    <sensor type="perspective"><ref id="f"/></sensor>
</scene>
"#;
    let e = fail(text);
    assert!(e.message.contains("cannot be used inside"), "{e}");
}

/// A camera looking down -z at a diffuse floor (z = 0, lit by a point light) and, in front of
/// it, a square area light of radiance (3, 2, 1) facing the camera, through `integrator`.
fn lit_floor(integrator: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    {integrator}
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/><rfilter type="box"/></film>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="10"/></transform>
        <bsdf type="diffuse"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate z="1"/></transform>
        <emitter type="area"><rgb name="radiance" value="3, 2, 1"/></emitter>
    </shape>
    <emitter type="point">
        <point name="position" x="1.5" y="1.5" z="0.5"/>
        <rgb name="intensity" value="5"/>
    </emitter>
</scene>
"#
    )
}

/// One pass of the progressive integrator: the image and the layers.
fn one_pass(scene: &Scene) -> caustic::integrator::progressive::PassOutput {
    let p = caustic::integrator::progressive::Progressive::new(scene);
    p.render_pass(0, 4, &caustic::progress::Progress::hidden(), &|| false)
        .unwrap()
}

#[test]
fn max_depth_1_renders_only_the_emitters_seen_directly_and_0_nothing() {
    // The light spans |x|, |y| < 0.5 at distance 4: atan(0.125) of the 20° half field of
    // view, so pixels 12..20 see it (11 and 20 are its edges); the corners see the floor.
    let light = Rgb::new(3.0, 2.0, 1.0);
    let floor_pixels = [(0, 0), (31, 0), (0, 31), (31, 31), (4, 16), (16, 28)];
    for integrator in ["path", "volpath", "ptracer"] {
        let depth = |d: &str| {
            load(&lit_floor(&format!(
                r#"<integrator type="{integrator}"><integer name="max_depth" value="{d}"/></integrator>"#
            )))
        };
        let image = one_pass(&depth("1")).image;
        for y in 13..19 {
            for x in 13..19 {
                let c = image.get(x, y);
                for (got, want) in [(c.x, light.x), (c.y, light.y), (c.z, light.z)] {
                    assert!(
                        (got - want).abs() <= 1e-5 * want,
                        "{integrator}: pixel ({x}, {y}) is {c:?}, not the light's radiance"
                    );
                }
            }
        }
        for &(x, y) in &floor_pixels {
            assert_eq!(
                image.get(x, y),
                Rgb::ZERO,
                "{integrator}: floor pixel ({x}, {y})"
            );
        }
        // At depth 2 the floor is lit (the test would pass vacuously otherwise).
        let lit = one_pass(&depth("2")).image;
        assert!(floor_pixels.iter().all(|&(x, y)| lit.get(x, y).y > 0.0));
        // Depth 0: black everywhere, as Mitsuba's path tracers return.
        let black = one_pass(&depth("0")).image;
        assert!(black.pixels.iter().all(|&c| c == Rgb::ZERO));
    }
}

#[test]
fn the_aov_integrator_renders_its_nested_integrator_with_caustics_layers() {
    use caustic::film::{LayerKind, LayerPixels};
    let text = lit_floor(
        r#"<integrator type="aov">
        <string name="aovs" value="dd.y:depth, nn:sh_normal,pos:position,uv:uv,pi:prim_index"/>
        <integrator type="path" name="my_image"><integer name="max_depth" value="1"/></integrator>
    </integrator>"#,
    );
    let loaded = load_with_warnings(&text);
    let scene = &loaded.scene;
    assert_eq!(
        scene.settings.layers,
        [LayerKind::Normal, LayerKind::Depth, LayerKind::Position]
    );
    // The nested integrator's settings: its max_depth.
    assert_eq!(scene.settings.max_depth, 0);
    // One warning at the `aovs` value: how the layers are named, and what is left out.
    let aov: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|w| w.field.contains("aovs"))
        .collect();
    assert_eq!(aov.len(), 1, "{:?}", loaded.warnings);
    let w = aov[0];
    assert_eq!(w.line, position_of(&text, "dd.y", 0).0);
    assert_eq!(w.field, "scene/integrator/string[@name='aovs']");
    for words in [
        "`dd.y:depth` as `depth.Y`",
        "`nn:sh_normal` as `normal.R/G/B`",
        "`uv:uv`, `pi:prim_index` are left out",
    ] {
        assert!(w.message.contains(words), "`{words}` not in: {}", w.message);
    }

    // The beauty is the nested integrator's (depth 1: the light only); the layers describe
    // the first hit.
    let out = one_pass(scene);
    assert_eq!(out.image.get(0, 0), Rgb::ZERO);
    assert!((out.image.get(16, 16).x - 3.0).abs() < 1e-5);
    let layer = |name: &str| &out.layers.iter().find(|l| l.name == name).unwrap().pixels;
    let LayerPixels::Y(depth) = layer("depth") else {
        panic!("depth is one channel")
    };
    // The light is 4 in front of the camera, whose rays start on the near plane (0.01).
    let centre = 16 * 32 + 16;
    assert!((depth[centre] - 4.0).abs() < 0.02, "{}", depth[centre]);
    let LayerPixels::Rgb(normal) = layer("normal") else {
        panic!("normal is RGB")
    };
    assert!((normal[centre].z - 1.0).abs() < 1e-5);
    assert!((normal[0].z - 1.0).abs() < 1e-5);

    // Without a nested integrator Mitsuba's aov returns no radiance: black, layers kept.
    let text =
        lit_floor(r#"<integrator type="aov"><string name="aovs" value="a:albedo"/></integrator>"#);
    let scene = load(&text);
    assert!(scene.settings.no_radiance);
    assert_eq!(scene.settings.layers, [LayerKind::Albedo]);
    let out = one_pass(&scene);
    assert!(out.image.pixels.iter().all(|&c| c == Rgb::ZERO));
    let LayerPixels::Rgb(albedo) = layer_of(&out, "albedo") else {
        panic!("albedo is RGB")
    };
    // Mitsuba's default diffuse reflectance, 0.5, on the floor.
    assert!((albedo[0].y - 0.5).abs() < 1e-5, "{:?}", albedo[0]);

    // Errors: no `aovs`, an unknown type, a malformed pair.
    let text = lit_floor(r#"<integrator type="aov"><integrator type="path"/></integrator>"#);
    let e = fail(&text);
    assert!(e.message.contains("needs its `aovs`"), "{e}");
    let text =
        lit_floor(r#"<integrator type="aov"><string name="aovs" value="d:dept"/></integrator>"#);
    let e = fail(&text);
    assert_error(
        &e,
        &text,
        "d:dept",
        0,
        "scene/integrator/string[@name='aovs']",
        &["unknown AOV type \"dept\"", "`depth`"],
    );
    let text =
        lit_floor(r#"<integrator type="aov"><string name="aovs" value="depth"/></integrator>"#);
    let e = fail(&text);
    assert!(e.message.contains("not a <name>:<type> pair"), "{e}");
}

fn layer_of<'a>(
    out: &'a caustic::integrator::progressive::PassOutput,
    name: &str,
) -> &'a caustic::film::LayerPixels {
    &out.layers.iter().find(|l| l.name == name).unwrap().pixels
}
