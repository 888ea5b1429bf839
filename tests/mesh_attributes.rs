//! Mitsuba's `mesh_attribute` texture bound to the meshes its materials are on, for every use:
//! nested in a checkerboard that several BSDFs share, a named texture or BSDF referred to from
//! several shapes; and each use that caustic cannot bind (a second, different mesh; a shape
//! that is not a mesh; an emitter) refused at its element, exit 2 from the command line.

use caustic::geometry::shape::Shape;
use caustic::geometry::{Ray, Vec3};
use caustic::io::scene::mitsuba::parse;
use caustic::material::Material;
use caustic::scene::Scene;
use caustic::texture::{TexPoint, Texture, Textured};
use std::path::{Path, PathBuf};

fn meshes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba_scenes/meshes")
}

/// A scene of `body` (with `$V` and `$F` the vertex- and face-coloured PLY files).
fn scene_xml(body: &str) -> String {
    let body = body
        .replace(
            "$V",
            &meshes().join("vertex_colors.ply").display().to_string(),
        )
        .replace(
            "$F",
            &meshes().join("face_colors.ply").display().to_string(),
        );
    format!("<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n{body}\n</scene>\n")
}

#[track_caller]
fn load(text: &str) -> Scene {
    parse(text, Path::new("test.xml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The error's message, checked to be at the line and column of the first `needle` in `text`.
#[track_caller]
fn fails_at(text: &str, needle: &str) -> String {
    let e = match parse(text, Path::new("test.xml")) {
        Ok(_) => panic!("the scene loaded:\n{text}"),
        Err(e) => e,
    };
    let at = text.find(needle).expect("needle in text");
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    assert_eq!((e.line, e.column), (line, column), "position of: {e}");
    e.to_string()
}

/// The colour object `i`'s diffuse reflectance takes where a ray down -z at (x, y) hits it.
fn reflectance_at(scene: &Scene, i: usize, x: f32, y: f32) -> caustic::color::Rgb {
    let object = &scene.objects[i];
    let Shape::Mesh(mesh) = &object.shape else {
        panic!("object {i} is not a mesh")
    };
    let ray = Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
    let hit = mesh.intersect(&ray, f32::INFINITY).expect("a hit");
    let Material::Diffuse(d) = scene.material_of(object) else {
        panic!("object {i} is not diffuse")
    };
    d.reflectance
        .eval(TexPoint::new(Default::default(), hit.prim))
}

#[test]
fn a_shared_checkerboard_binds_its_mesh_attribute_for_every_bsdf() {
    // The checkerboard is read at the top level, before any BSDF, and each of two BSDFs refers
    // to it; the two shapes are the same mesh (the file loaded twice). Both bind the nested
    // mesh_attribute: before, neither did, and the texture was silently zero.
    let text = scene_xml(
        r#"<texture type="checkerboard" id="checks">
    <texture type="mesh_attribute" name="color0"><string name="name" value="vertex_color"/></texture>
    <rgb name="color1" value="0.5"/>
</texture>
<shape type="ply"><string name="filename" value="$V"/><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></shape>
<shape type="ply"><string name="filename" value="$V"/><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></shape>"#,
    );
    let scene = load(&text);
    for i in 0..2 {
        let Material::Diffuse(d) = scene.material_of(&scene.objects[i]) else {
            panic!()
        };
        let Textured::Texture(t) = &d.reflectance else {
            panic!()
        };
        let Texture::Checkerboard(c) = &**t else {
            panic!()
        };
        let Textured::Texture(inner) = &c.color0 else {
            panic!()
        };
        let Texture::MeshAttribute(m) = &**inner else {
            panic!()
        };
        assert!(m.is_bound(), "object {i}");
        // uv (0, 0) is on color0: the left square's pure red.
        let c = reflectance_at(&scene, i, -1.5, 0.0);
        assert!(
            (c - caustic::color::Rgb::X).abs().max_element() < 1e-6,
            "{c}"
        );
    }
}

#[test]
fn a_shared_checkerboard_on_a_second_mesh_is_refused_naming_both() {
    let text = scene_xml(
        r#"<texture type="checkerboard" id="checks">
    <texture type="mesh_attribute" name="color0"><string name="name" value="face_color"/></texture>
</texture>
<shape type="ply"><string name="filename" value="$F"/><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></shape>
<shape type="ply" id="second"><string name="filename" value="$F"/><transform name="to_world"><translate x="2"/></transform><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></shape>"#,
    );
    let second = text.find("id=\"second\"").unwrap();
    let needle = &text[second..];
    let at = second + needle.find("<ref name=\"reflectance\"").unwrap();
    let e = fails_at(&text, &text[at..at + 60]);
    crate::common::assert_says(
        &e,
        &[
            "test.xml:",
            "ref[@name='reflectance']",
            "mesh_attribute \"face_color\" (at line 4, column 5, inside this texture)",
            "already bound to another mesh (the shape at line 6, column 1)",
            "this shape at line 7, column 1",
        ],
    );
}

#[test]
fn a_material_on_two_different_meshes_is_refused_at_its_texture() {
    let text = scene_xml(
        r#"<bsdf type="diffuse" id="coloured">
    <texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/></texture>
</bsdf>
<shape type="ply"><string name="filename" value="$V"/><ref id="coloured"/></shape>
<shape type="ply"><string name="filename" value="$V"/><transform name="to_world"><scale value="2"/></transform><ref id="coloured"/></shape>"#,
    );
    let e = fails_at(&text, "<texture type=\"mesh_attribute\"");
    crate::common::assert_says(
        &e,
        &[
            "scene/bsdf[@id='coloured']/texture[@name='reflectance']",
            "mesh_attribute \"vertex_color\" is already bound to another mesh (the shape at line 6, column 1)",
            "this shape at line 7, column 1",
            "give each shape its own <bsdf>",
        ],
    );
    // The same file twice, unmoved, is the same mesh: allowed.
    let same = text.replace(
        r#"<transform name="to_world"><scale value="2"/></transform>"#,
        "",
    );
    load(&same);
}

#[test]
fn a_nested_mesh_attribute_off_a_mesh_or_on_a_light_is_refused() {
    const CHECKERBOARD: &str = "<texture type=\"checkerboard\"";
    let nested = r#"<texture type="checkerboard" name="PARAMETER">
    <texture type="mesh_attribute" name="color1"><string name="name" value="vertex_color"/></texture>
</texture>"#;
    // (shape or light, where the error is, what it says)
    let cases = [
        (
            format!(
                r#"<shape type="sphere"><bsdf type="diffuse">{}</bsdf></shape>"#,
                nested.replace("PARAMETER", "reflectance")
            ),
            CHECKERBOARD,
            "mesh_attribute \"vertex_color\" (at line 4, column 5, inside this texture) is on a \"sphere\" shape",
        ),
        (
            format!(
                r#"<shape type="ply"><string name="filename" value="$F"/><bsdf type="diffuse">{}</bsdf></shape>"#,
                nested.replace("PARAMETER", "reflectance")
            ),
            CHECKERBOARD,
            "the mesh has no attribute \"vertex_color\" (it has face_color)",
        ),
        (
            format!(
                r#"<shape type="ply"><string name="filename" value="$V"/><emitter type="area">{}</emitter></shape>"#,
                nested.replace("PARAMETER", "radiance")
            ),
            CHECKERBOARD,
            "`radiance` is or holds a \"mesh_attribute\"",
        ),
        (
            r#"<emitter type="spot"><texture type="mesh_attribute" name="texture"><string name="name" value="vertex_color"/></texture></emitter>"#.to_string(),
            "<texture type=\"mesh_attribute\"",
            "spot light's `texture` is or holds",
        ),
    ];
    for (body, at, says) in cases {
        let e = fails_at(&scene_xml(&body), at);
        assert!(e.contains(says), "{e}");
    }
}

#[test]
fn a_checkerboard_on_a_scalar_parameter_reads_its_mesh_attribute_as_a_scalar() {
    // Mitsuba's checkerboard eval_1 calls its checks' eval_1, which a three-channel attribute
    // does not have: refused at the use, as a direct one is.
    let text = scene_xml(
        r#"<shape type="ply"><string name="filename" value="$V"/><bsdf type="roughconductor"><texture type="checkerboard" name="alpha">
    <texture type="mesh_attribute" name="color0"><string name="name" value="vertex_color"/></texture>
</texture></bsdf></shape>"#,
    );
    let e = fails_at(&text, "<texture type=\"checkerboard\"");
    assert!(e.contains("3 channels") && e.contains("scalar"), "{e}");
}

#[test]
fn the_command_line_refuses_a_second_mesh_with_exit_2() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mesh_attributes");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.xml");
    let text = scene_xml(
        r#"<texture type="mesh_attribute" id="colours"><string name="name" value="vertex_color"/></texture>
<shape type="ply"><string name="filename" value="$V"/><bsdf type="diffuse"><ref name="reflectance" id="colours"/></bsdf></shape>
<shape type="ply"><string name="filename" value="$F"/><bsdf type="diffuse"><ref name="reflectance" id="colours"/></bsdf></shape>"#,
    );
    std::fs::write(&scene, &text).unwrap();
    let out = dir.join("out.exr");
    let _ = std::fs::remove_file(&out);
    let run = crate::common::render_command(&scene, &out);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    // Said at the second <ref>, naming both shapes.
    crate::common::assert_says(
        &stderr,
        &[
            "scene.xml:5:",
            "scene/shape[2]/bsdf/ref[@name='reflectance']",
            "mesh_attribute \"vertex_color\" is already bound to another mesh (the shape at line 4, column 1)",
            "this shape at line 5, column 1",
        ],
    );
    assert!(!out.exists());
}
