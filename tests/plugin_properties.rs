//! The plugins other than BSDFs read one description in both scene formats: for every
//! texture type the two formats share, a TOML texture and a Mitsuba `<texture>` giving every
//! shared parameter of its table (`caustic::plugin::texture::TYPES`) a value other than its
//! default make the same texture; TOML textures nest and fail at their field. The same holds
//! of lights (the projector included), of the shapes both formats have and of area emitters.

use caustic::io::scene::SceneError;
use caustic::io::scene::{mitsuba, toml};
use caustic::material::Material;
use caustic::plugin::{Formats, parameters};
use std::path::{Path, PathBuf};

/// Where the scenes of these tests say they are: beside the textures they name.
fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba_scenes/textures")
}

const CAMERA: &str = "[camera]\nposition = [0.0, 0.0, 10.0]\nlook_at = [0.0, 0.0, 0.0]\n";

/// The material of a TOML scene's `[materials.m]` (its lines after the header).
fn toml_material(body: &str) -> Result<Material, SceneError> {
    let text = format!("{CAMERA}[materials.m]\n{body}");
    toml::parse(&text, &folder().join("t.toml")).map(|s| s.materials[0].clone())
}

/// The material of a Mitsuba sphere's `<bsdf>` (its contents).
fn mitsuba_material(kind: &str, body: &str) -> Material {
    let text = format!(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">\
         <bsdf type=\"{kind}\">{body}</bsdf></shape></scene>"
    );
    let scene =
        mitsuba::parse(&text, &folder().join("t.xml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    scene.material_of(&scene.objects[0]).clone()
}

/// A value other than the default for parameter `name` of a texture, taking `kind`, in TOML
/// and in Mitsuba's syntax; `v` varies from one parameter to the next.
fn test_value(name: &str, kind: &str, default: &str, v: f32) -> (String, String) {
    let (g, b) = (v + 0.01, v + 0.02);
    match name {
        "filename" => (
            "filename = \"rgb8.png\"".into(),
            "<string name=\"filename\" value=\"rgb8.png\"/>".into(),
        ),
        "filter_type" => (
            "filter_type = \"nearest\"".into(),
            "<string name=\"filter_type\" value=\"nearest\"/>".into(),
        ),
        "wrap_mode" => (
            "wrap_mode = \"mirror\"".into(),
            "<string name=\"wrap_mode\" value=\"mirror\"/>".into(),
        ),
        _ if kind == "boolean" => {
            let on = default != "true";
            (
                format!("{name} = {on}"),
                format!("<boolean name=\"{name}\" value=\"{on}\"/>"),
            )
        }
        _ if kind.starts_with("number, colour") => (
            format!("{name} = [{v}, {g}, {b}]"),
            format!("<rgb name=\"{name}\" value=\"{v}, {g}, {b}\"/>"),
        ),
        _ if kind.starts_with("number") => (
            format!("{name} = {v}"),
            format!("<float name=\"{name}\" value=\"{v}\"/>"),
        ),
        _ => panic!("no test value for `{name}`, a {kind}"),
    }
}

#[test]
fn every_shared_texture_parameter_means_the_same_in_toml_and_mitsuba() {
    use caustic::plugin::texture::TYPES;
    let mut tested = 0;
    for &(kind, table, formats) in TYPES {
        if formats != Formats::Both {
            continue;
        }
        let (mut toml, mut xml) = (Vec::new(), String::new());
        for (i, p) in parameters(table).enumerate() {
            if p.formats != Formats::Both {
                continue;
            }
            let (t, x) = test_value(p.name, p.kind, p.default, 0.1 + 0.05 * i as f32);
            toml.push(t);
            xml += &x;
            tested += 1;
        }
        let from_toml = toml_material(&format!(
            "type = \"diffuse\"\nreflectance = {{ type = \"{kind}\", {} }}\n",
            toml.join(", ")
        ))
        .unwrap_or_else(|e| panic!("{kind}: {e}"));
        let from_mitsuba = mitsuba_material(
            "diffuse",
            &format!("<texture type=\"{kind}\" name=\"reflectance\">{xml}</texture>"),
        );
        assert_eq!(from_toml, from_mitsuba, "{kind}:\n{toml:?}\n{xml}");
        let Material::Diffuse(d) = &from_toml else {
            panic!("{kind}: not a diffuse material");
        };
        assert!(d.reflectance.is_textured(), "{kind}: the texture is lost");
    }
    assert!(tested >= 7, "{tested} parameters tested");
}

#[test]
fn toml_textures_nest_and_read_where_a_number_goes() {
    let nested = toml_material(
        "type = \"principled\"\n\
         base_color = { type = \"checkerboard\", color0 = { type = \"bitmap\", \
         filename = \"rgb8.png\", raw = true }, color1 = [0.1, 0.2, 0.3] }\n\
         roughness = { type = \"checkerboard\", color0 = 0.05, color1 = 0.4 }\n",
    )
    .unwrap();
    let same = mitsuba_material(
        "principled",
        "<texture type=\"checkerboard\" name=\"base_color\">\
           <texture type=\"bitmap\" name=\"color0\">\
             <string name=\"filename\" value=\"rgb8.png\"/><boolean name=\"raw\" value=\"true\"/>\
           </texture>\
           <rgb name=\"color1\" value=\"0.1, 0.2, 0.3\"/>\
         </texture>\
         <texture type=\"checkerboard\" name=\"roughness\">\
           <float name=\"color0\" value=\"0.05\"/><float name=\"color1\" value=\"0.4\"/>\
         </texture>",
    );
    assert_eq!(nested, same);
}

#[track_caller]
fn assert_error(body: &str, line: usize, field: &str, words: &str) {
    let e = toml_material(body).expect_err("the scene loaded");
    // The camera takes three lines, the header one.
    assert_eq!((e.line, e.field.as_str()), (line + 4, field), "{e}");
    assert!(e.message.contains(words), "`{words}` not in: {e}");
}

#[test]
fn bad_toml_textures_fail_at_their_field() {
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"bitmapp\", filename = \"rgb8.png\" }\n",
        2,
        "materials.m.reflectance.type",
        "unknown texture type \"bitmapp\" (did you mean \"bitmap\"?)",
    );
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"bitmap\", filname = \"rgb8.png\" }\n",
        2,
        "materials.m.reflectance.filname",
        "unknown field `filname` (did you mean `filename`?)",
    );
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"bitmap\" }\n",
        2,
        "materials.m.reflectance.filename",
        "needs its image: filename = \"...\"",
    );
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"bitmap\", filename = \"none.png\" }\n",
        2,
        "materials.m.reflectance.filename",
        "cannot read the texture",
    );
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"checkerboard\", color0 = [2.0, 0.0, 0.0] }\n",
        2,
        "materials.m.reflectance.color0[0]",
        "must lie in [0, 1]",
    );
    assert_error(
        "type = \"diffuse\"\nreflectance = { type = \"mesh_attribute\", name = \"vertex_color\" }\n",
        2,
        "materials.m.reflectance.type",
        "expected one of \"bitmap\", \"checkerboard\", \"rawconstant\"",
    );
    assert_error(
        "type = \"dielectric\"\nint_ior = { type = \"checkerboard\" }\n",
        2,
        "materials.m.int_ior",
        "a number or a string naming a material",
    );
}

/// A value other than the default for parameter `name` of a light, in TOML and in Mitsuba's
/// syntax (`v` varies from one parameter to the next).
fn light_value(name: &str, kind: &str, v: f32) -> (String, String) {
    let (g, b) = (v + 0.5, v + 1.0);
    match (name, kind) {
        ("cutoff_angle", _) => ("cutoff_angle = 35.0".into(), float(name, 35.0)),
        ("beam_width", _) => ("beam_width = 12.5".into(), float(name, 12.5)),
        ("position", _) => (
            format!("position = [{v}, {g}, {b}]"),
            format!("<point name=\"position\" x=\"{v}\" y=\"{g}\" z=\"{b}\"/>"),
        ),
        ("direction", _) => (
            format!("direction = [{v}, -{g}, {b}]"),
            format!("<vector name=\"direction\" x=\"{v}\" y=\"-{g}\" z=\"{b}\"/>"),
        ),
        (_, k) if k.starts_with("colour") => (
            format!("{name} = [{v}, {g}, {b}]"),
            format!("<rgb name=\"{name}\" value=\"{v}, {g}, {b}\"/>"),
        ),
        (_, "number") => (format!("{name} = {v}"), float(name, v)),
        (_, "boolean") => (
            format!("{name} = true"),
            format!("<boolean name=\"{name}\" value=\"true\"/>"),
        ),
        _ => panic!("no test value for `{name}`, a {kind}"),
    }
}

fn float(name: &str, v: f32) -> String {
    format!("<float name=\"{name}\" value=\"{v}\"/>")
}

/// Every parameter the two formats share means the same in both: for each light type of
/// `caustic::plugin::light::TYPES`, a TOML `[[lights]]` entry and a Mitsuba `<emitter>` giving
/// every shared parameter a value other than its default make the same light (the TOML spot
/// placed where Mitsuba's is without a `to_world`: at the origin, along +z; the environment
/// map's image named as each format names it).
#[test]
fn every_shared_light_parameter_means_the_same_in_toml_and_mitsuba() {
    use caustic::plugin::light::TYPES;
    let mut tested = 0;
    for &(kind, table, _) in TYPES {
        let mut toml = format!("[[lights]]\ntype = \"{kind}\"\n");
        let mut xml = String::new();
        for (i, p) in parameters(table).enumerate() {
            if p.formats != Formats::Both {
                continue;
            }
            let (t, x) = light_value(p.name, p.kind, 0.25 + 0.5 * i as f32);
            toml += &format!("{t}\n");
            xml += &x;
            tested += 1;
        }
        // What each format requires and names its own way.
        match kind {
            "spot" | "projector" => {
                toml += "position = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, 4.0]\n"
            }
            "envmap" => {
                toml += "file = \"rgb8.png\"\n";
                xml += "<string name=\"filename\" value=\"rgb8.png\"/>";
            }
            _ => {}
        }
        let (from_toml, from_mitsuba, scene) =
            read_both(kind, &format!("{CAMERA}{toml}"), "emitter", &xml);
        assert_eq!(
            from_toml.lights, from_mitsuba.lights,
            "{kind}:\n{toml}\n{scene}"
        );
    }
    assert!(tested >= 10, "{tested} parameters tested");
}

/// That `e` is at line `line` of the scene and names `field`.
#[track_caller]
fn assert_at(e: &SceneError, line: usize, field: &str) {
    assert_eq!((e.line, e.field.as_str()), (line, field), "{e}");
}

#[test]
fn bad_lights_fail_at_their_field_in_both_formats() {
    let toml_error = |lights: &str| {
        let text = format!("{CAMERA}{lights}");
        toml::parse(&text, &folder().join("t.toml")).expect_err("the scene loaded")
    };
    let e = toml_error(
        "[[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\nlook_at = [0, 0, 0]\ncutof_angle = 30\n",
    );
    assert_at(&e, 8, "lights[0].cutof_angle");
    assert!(e.message.contains("(did you mean `cutoff_angle`?)"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"constant\"\nradiance = [1, -1, 1]\n");
    assert_at(&e, 6, "lights[0].radiance[1]");
    assert!(e.message.contains("at least 0"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n");
    assert_at(&e, 6, "lights[0].direction");
    assert!(e.message.contains("non-zero direction"), "{e}");
    let e = toml_error("[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nto_world = 1\n");
    assert_eq!(e.field, "lights[0].to_world", "{e}");
    let scene = "<scene version=\"3.0.0\"><sensor type=\"perspective\"/>\
                 <emitter type=\"spot\"><float name=\"cutoff_angle\" value=\"180\"/></emitter>\
                 </scene>";
    let e = mitsuba::parse(scene, &folder().join("t.xml")).expect_err("the scene loaded");
    assert!(e.field.ends_with("float[@name='cutoff_angle']"), "{e}");
    assert!(
        e.message.contains("strictly between 0 and 180 degrees"),
        "{e}"
    );
}

/// A TOML scene with one `[[shapes]]` entry (its lines after `type`), and a Mitsuba scene
/// with one `<shape>` (its contents).
fn shapes(
    kind: &str,
    toml_body: &str,
    xml_body: &str,
) -> (caustic::scene::Scene, caustic::scene::Scene) {
    let text = format!(
        "{CAMERA}[materials.m]\ntype = \"diffuse\"\n[[shapes]]\ntype = \"{kind}\"\n\
         material = \"m\"\n{toml_body}"
    );
    let (from_toml, from_mitsuba, _) = read_both(kind, &text, "shape", xml_body);
    (from_toml, from_mitsuba)
}

/// The TOML scene `toml_text`, and the Mitsuba scene of one `<ELEMENT type="KIND">` holding
/// `xml_body`, both of which must load: the two, and the Mitsuba scene's text.
fn read_both(
    kind: &str,
    toml_text: &str,
    element: &str,
    xml_body: &str,
) -> (caustic::scene::Scene, caustic::scene::Scene, String) {
    let from_toml = toml::parse(toml_text, &folder().join("t.toml"))
        .unwrap_or_else(|e| panic!("{kind}: {e}\n{toml_text}"));
    let scene = format!(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"/>\
         <{element} type=\"{kind}\">{xml_body}</{element}></scene>"
    );
    let from_mitsuba = mitsuba::parse(&scene, &folder().join("t.xml"))
        .unwrap_or_else(|e| panic!("{kind}: {e}\n{scene}"));
    (from_toml, from_mitsuba, scene)
}

/// The shapes both formats have, with their shared parameters given (values whose
/// arithmetic is exact, so that Mitsuba's `to_world · translate · scale` and TOML's centre and
/// radius make the same sphere to the bit) or with every default, are the same shape, read by
/// the same constructor (`caustic::plugin::shape`). The cylinders differ by design (TOML's is
/// closed and stands on +y, Mitsuba's is open along +z): their shared `radius` gives the same
/// width.
#[test]
fn every_shared_shape_parameter_means_the_same_in_toml_and_mitsuba() {
    use caustic::plugin::shape::TYPES;
    let both: Vec<&str> = TYPES
        .iter()
        .filter(|&&(_, _, f)| f == Formats::Both)
        .map(|&(n, _, _)| n)
        .collect();
    assert_eq!(both, ["rectangle", "disk", "sphere", "cylinder"]);
    for &(kind, table, formats) in TYPES {
        if formats != Formats::Both {
            continue;
        }
        let shared: Vec<&str> = parameters(table)
            .filter(|p| p.formats == Formats::Both)
            .map(|p| p.name)
            .collect();
        let (toml, xml) = match kind {
            "sphere" => {
                assert_eq!(shared, ["center", "radius"]);
                (
                    "center = [0.25, -0.75, 1.5]\nradius = 2.0\n",
                    "<point name=\"center\" x=\"0.25\" y=\"-0.75\" z=\"1.5\"/>\
                     <float name=\"radius\" value=\"2\"/>",
                )
            }
            "cylinder" => {
                assert_eq!(shared, ["radius"]);
                ("radius = 0.75\n", "<float name=\"radius\" value=\"0.75\"/>")
            }
            _ => {
                assert!(shared.is_empty(), "{kind}: {shared:?}");
                ("", "")
            }
        };
        let (from_toml, from_mitsuba) = shapes(kind, toml, xml);
        let (a, b) = (&from_toml.objects[0].shape, &from_mitsuba.objects[0].shape);
        if kind == "cylinder" {
            let (a, b) = (a.bounds().unwrap(), b.bounds().unwrap());
            assert_eq!((a.max - a.min).x, 1.5, "{a:?}");
            assert_eq!((a.max - a.min).x, (b.max - b.min).x, "{a:?} {b:?}");
        } else {
            assert_eq!(a, b, "{kind}");
        }
    }
    // And the defaults of the sphere: Mitsuba's unit sphere at the origin.
    let (a, b) = shapes("sphere", "center = [0, 0, 0]\nradius = 1\n", "");
    assert_eq!(a.objects[0].shape, b.objects[0].shape);
}

/// An area emitter's radiance is read by one constructor (`caustic::plugin::light::area`):
/// TOML's `emission` on a shape and Mitsuba's `radiance` of a nested `<emitter type="area">`
/// make the same emitting object and the same area light, as the image each names does.
#[test]
fn area_emitters_mean_the_same_in_toml_and_mitsuba() {
    let (a, b) = shapes(
        "rectangle",
        "emission = [0.5, 2.0, 7.25]\n",
        "<emitter type=\"area\"><rgb name=\"radiance\" value=\"0.5, 2, 7.25\"/></emitter>",
    );
    assert!(a.objects[0].emission.is_some());
    assert_eq!(a.objects[0].emission, b.objects[0].emission);
    assert_eq!(a.lights, b.lights);
    let (a, b) = shapes(
        "disk",
        "emission = \"rgb8.png\"\n",
        "<emitter type=\"area\"><texture type=\"bitmap\" name=\"radiance\">\
         <string name=\"filename\" value=\"rgb8.png\"/></texture></emitter>",
    );
    assert!(a.objects[0].emission.as_ref().unwrap().is_textured());
    assert_eq!(a.objects[0].emission, b.objects[0].emission);
}

#[test]
fn bad_shapes_fail_at_their_field_in_both_formats() {
    let toml_error = |body: &str| {
        let text = format!("{CAMERA}[materials.m]\n[[shapes]]\nmaterial = \"m\"\n{body}");
        toml::parse(&text, &folder().join("t.toml")).expect_err("the scene loaded")
    };
    let e = toml_error("type = \"cylinder\"\nemission = [1, 1, 1]\n");
    assert_at(&e, 8, "shapes[0].emission");
    assert!(e.message.contains("unknown field `emission`"), "{e}");
    let e = toml_error("type = \"rectangle\"\nsize = [1, 0, 1]\n");
    assert_eq!(e.field, "shapes[0].size[1]", "{e}");
    assert!(e.message.contains("greater than 0"), "{e}");
    let e = toml_error("type = \"disk\"\nemission = [1, -1, 1]\n");
    assert_eq!(e.field, "shapes[0].emission[1]", "{e}");
    assert!(e.message.contains("at least 0"), "{e}");
    let e = toml_error("type = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nto_world = 1\n");
    assert_eq!(e.field, "shapes[0].to_world", "{e}");
    let xml_error = |shape: &str| {
        let scene =
            format!("<scene version=\"3.0.0\"><sensor type=\"perspective\"/>{shape}</scene>");
        mitsuba::parse(&scene, &folder().join("t.xml")).expect_err("the scene loaded")
    };
    let e = xml_error("<shape type=\"sphere\"><float name=\"radus\" value=\"2\"/></shape>");
    assert!(e.field.ends_with("float[@name='radus']"), "{e}");
    assert!(e.message.contains("(did you mean `radius`?)"), "{e}");
    let e = xml_error("<shape type=\"cube\"><float name=\"size\" value=\"2\"/></shape>");
    assert!(e.message.contains("unknown parameter `size`"), "{e}");
    let e = xml_error(
        "<shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/>\
         <float name=\"shape_index\" value=\"1\"/></shape>",
    );
    assert!(e.message.contains("must be an <integer>"), "{e}");
    let e = xml_error(
        "<shape type=\"rectangle\"><emitter type=\"area\">\
         <transform name=\"to_world\"><translate x=\"1\"/></transform></emitter></shape>",
    );
    assert!(e.message.contains("takes no `to_world`"), "{e}");
}
