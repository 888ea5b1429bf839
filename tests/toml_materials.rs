//! The physically based materials in TOML scenes: every kind with Mitsuba's parameter names,
//! materials made of others (by name, in any order), and bad input at its line and field.

use caustic::color::Rgb;
use caustic::io::scene::SceneError;
use caustic::io::scene::toml::parse;
use caustic::material::*;
use std::path::Path;

const CAMERA: &str = "[camera]\nposition = [0.0, 0.0, 10.0]\nlook_at = [0.0, 0.0, 0.0]\n";

fn materials(text: &str) -> Vec<Material> {
    let full = format!("{CAMERA}{text}");
    parse(&full, Path::new("m.toml"))
        .unwrap_or_else(|e| panic!("{e}\n{full}"))
        .materials
}

fn error(text: &str) -> SceneError {
    let full = format!("{CAMERA}{text}");
    match parse(&full, Path::new("m.toml")) {
        Ok(_) => panic!("the scene loaded:\n{full}"),
        Err(e) => e,
    }
}

#[track_caller]
fn assert_error(text: &str, line: usize, field: &str, words: &str) {
    let e = error(text);
    // The camera takes three lines.
    assert_eq!((e.line, e.field.as_str()), (line + 3, field), "{e}");
    assert!(e.message.contains(words), "`{words}` not in: {e}");
}

#[test]
fn every_kind_reads_with_mitsubas_names_and_defaults() {
    let m = materials(
        r#"
[materials.gold]
type = "roughconductor"
material = "Au"
distribution = "ggx"
alpha_u = 0.05
alpha_v = 0.3

[materials.frosted]
type = "roughdielectric"
int_ior = "bk7"
alpha = 0.2

[materials.pane]
type = "thindielectric"

[materials.red_plastic]
type = "plastic"
diffuse_reflectance = [0.8, 0.1, 0.1]
nonlinear = true

[materials.matte_plastic]
type = "roughplastic"
distribution = "ggx"
alpha = 0.3

[materials.car_paint]
type = "principled"
base_color = [0.1, 0.2, 0.8]
metallic = 0.3
clearcoat = 1.0
roughness = 0.4

[materials.copper]
type = "conductor"
material = "Cu"
"#,
    );
    let Material::RoughConductor(gold) = &m[0] else {
        panic!("{:?}", m[0])
    };
    assert_eq!(gold.distribution.kind, MicrofacetKind::Ggx);
    assert_eq!(
        (
            gold.distribution.alpha_u.clone(),
            gold.distribution.alpha_v.clone()
        ),
        (0.05.into(), 0.3.into())
    );
    assert!((gold.eta.mean().x - 0.143_036).abs() < 1e-5);
    let Material::RoughDielectric(frosted) = &m[1] else {
        panic!()
    };
    assert!((frosted.eta - 1.5046).abs() < 1e-6);
    assert_eq!(frosted.distribution.kind, MicrofacetKind::Beckmann);
    let Material::ThinDielectric(pane) = &m[2] else {
        panic!()
    };
    assert_eq!(pane.eta, 1.5);
    let Material::Plastic(p) = &m[3] else {
        panic!()
    };
    assert!(p.nonlinear && p.diffuse_reflectance == Rgb::new(0.8, 0.1, 0.1).into());
    let Material::RoughPlastic(p) = &m[4] else {
        panic!()
    };
    assert_eq!(p.distribution.alpha_u, 0.3);
    let Material::Principled(p) = &m[5] else {
        panic!()
    };
    assert!(p.has.metallic && p.has.clearcoat && !p.has.sheen);
    let Material::Conductor(c) = &m[6] else {
        panic!()
    };
    assert!(c.complex_ior.is_some());
}

#[test]
fn materials_made_of_others_name_them_in_any_order() {
    let m = materials(
        r#"
[materials.leaf]
type = "mask"
opacity = 0.7
bsdf = "green"

[materials.sheet]
type = "twosided"
bsdfs = ["green", "gold"]

[materials.mix]
type = "blendbsdf"
weight = 0.25
bsdfs = ["green", "gold"]

[materials.green]
type = "diffuse"
reflectance = [0.1, 0.6, 0.1]

[materials.gold]
type = "roughconductor"
material = "Au"
"#,
    );
    let Material::Mask(leaf) = &m[0] else {
        panic!()
    };
    assert_eq!(leaf.opacity, 0.7.into());
    assert!(matches!(leaf.material, Material::Diffuse(_)));
    let Material::TwoSided(sheet) = &m[1] else {
        panic!()
    };
    assert!(matches!(sheet.front, Material::Diffuse(_)));
    assert!(matches!(sheet.back, Material::RoughConductor(_)));
    let Material::Blend(mix) = &m[2] else {
        panic!()
    };
    assert_eq!(mix.weight, 0.25.into());
    assert_eq!(m.len(), 5);
}

#[test]
fn bad_materials_are_errors_at_their_field() {
    assert_error(
        "[materials.m]\ntype = \"roughconductor\"\nmaterial = \"Aux\"\n",
        3,
        "materials.m.material",
        "unknown conductor \"Aux\"",
    );
    assert_error(
        "[materials.m]\ntype = \"roughconductor\"\ndistribution = \"phong\"\n",
        3,
        "materials.m.distribution",
        "unknown distribution",
    );
    assert_error(
        "[materials.m]\ntype = \"roughdielectric\"\nalpha = 0.1\nalpha_u = 0.2\nalpha_v = 0.2\n",
        3,
        "materials.m.alpha",
        "either `alpha`",
    );
    assert_error(
        "[materials.m]\ntype = \"roughplastic\"\nalpha_u = 0.2\n",
        3,
        "materials.m.alpha_u",
        "`alpha_u` needs `alpha_v` too",
    );
    assert_error(
        "[materials.m]\ntype = \"roughdielectric\"\nint_ior = 1.3\next_ior = 1.3\n",
        3,
        "materials.m.int_ior",
        "must differ",
    );
    assert_error(
        "[materials.m]\ntype = \"mask\"\nbsdf = \"nothing\"\n",
        3,
        "materials.m.bsdf",
        "no material named \"nothing\"",
    );
    assert_error(
        "[materials.a]\ntype = \"mask\"\nbsdf = \"b\"\n[materials.b]\ntype = \"mask\"\nbsdf = \"a\"\n",
        6,
        "materials.b.bsdf",
        "contains itself",
    );
    assert_error(
        "[materials.m]\ntype = \"blendbsdf\"\nweight = 0.5\nbsdfs = [\"m\"]\n",
        4,
        "materials.m.bsdfs",
        "array of 2 material names",
    );
    assert_error(
        "[materials.g]\ntype = \"dielectric\"\n[materials.m]\ntype = \"twosided\"\nbsdf = \"g\"\n",
        5,
        "materials.m.bsdf",
        "transmits light",
    );
    assert_error(
        "[materials.m]\ntype = \"principled\"\neta = 1.4\nspecular = 0.2\n",
        4,
        "materials.m.specular",
        "either `eta` or `specular`",
    );
    assert_error(
        "[materials.m]\ntype = \"plastic\"\nint_ior = \"unobtainium\"\n",
        3,
        "materials.m.int_ior",
        "unknown material \"unobtainium\"",
    );
}

/// A TOML `principledthin` is the material the Mitsuba reader makes of the same parameters:
/// the same defaults, the same parts switched on.
#[test]
fn principledthin_reads_as_mitsuba_reads_it() {
    let toml = materials(
        r#"
[materials.sheet]
type = "principledthin"
base_color = [0.7, 0.2, 0.1]
roughness = 0.3
spec_trans = 0.6
eta = 1.33
sheen = 0.5
diff_trans = 1.4
specular_reflectance_sampling_rate = 2.0

[materials.plain]
type = "principledthin"
"#,
    );
    let xml = r#"<scene version="3.0.0">
  <sensor type="perspective"/>
  <bsdf type="principledthin" id="sheet">
    <rgb name="base_color" value="0.7, 0.2, 0.1"/>
    <float name="roughness" value="0.3"/>
    <float name="spec_trans" value="0.6"/>
    <float name="eta" value="1.33"/>
    <float name="sheen" value="0.5"/>
    <float name="diff_trans" value="1.4"/>
    <float name="specular_reflectance_sampling_rate" value="2"/>
  </bsdf>
  <bsdf type="principledthin" id="plain"/>
  <shape type="sphere"><ref id="sheet"/></shape>
  <shape type="sphere"><point name="center" x="3" y="0" z="0"/><ref id="plain"/></shape>
</scene>"#;
    let scene = caustic::io::scene::mitsuba::parse(xml, Path::new("m.xml")).unwrap();
    let thin: Vec<&Material> = scene
        .materials
        .iter()
        .filter(|m| matches!(m, Material::PrincipledThin(_)))
        .collect();
    assert_eq!(thin.len(), 2, "{:?}", scene.materials);
    assert_eq!(&toml[0], thin[0]);
    assert_eq!(&toml[1], thin[1]);
    let Material::PrincipledThin(sheet) = &toml[0] else {
        panic!()
    };
    assert!(sheet.has.spec_trans && sheet.has.sheen && sheet.has.diff_trans);
    assert!(!sheet.has.flatness && !sheet.has.anisotropic);
    assert_error(
        "[materials.m]\ntype = \"principledthin\"\ndiff_trans = 2.5\n",
        3,
        "materials.m.diff_trans",
        "in [0, 2]",
    );
}

/// Every parameter the two formats share means the same in both: for each BSDF type, a TOML
/// material and a Mitsuba `<bsdf>` giving every shared parameter of its table
/// (`caustic::plugin::bsdf::TYPES`) a value other than its default make the same material. A
/// parameter added to a table is tested here without a line more.
#[test]
fn every_shared_parameter_means_the_same_in_toml_and_mitsuba() {
    use caustic::plugin::{Formats, bsdf::COMPOSITES, bsdf::TYPES, parameters};
    // Parameters that exclude others given here (`alpha` against `alpha_u`/`alpha_v`,
    // `specular` against `eta`, `material` against `eta`/`k`).
    const EXCLUDED: &[&str] = &["alpha_u", "alpha_v", "specular", "material"];
    let mut tested = 0;
    let shared =
        |&&(k, _, f): &&(&str, &str, Formats)| f == Formats::Both && !COMPOSITES.contains(&k);
    for &(kind, table, _) in TYPES.iter().filter(shared) {
        let (mut toml, mut xml) = (String::new(), String::new());
        for (i, p) in parameters(table).enumerate() {
            if p.formats != Formats::Both || EXCLUDED.contains(&p.name) {
                continue;
            }
            let v = 0.1 + 0.05 * i as f32;
            let name = p.name;
            if p.kind.starts_with("colour") {
                let (g, b) = (v + 0.01, v + 0.02);
                toml += &format!("{name} = [{v}, {g}, {b}]\n");
                xml += &format!("<rgb name=\"{name}\" value=\"{v}, {g}, {b}\"/>");
            } else if p.kind.starts_with("number") {
                toml += &format!("{name} = {v}\n");
                xml += &format!("<float name=\"{name}\" value=\"{v}\"/>");
            } else if p.kind == "boolean" {
                let b = p.default != "true";
                toml += &format!("{name} = {b}\n");
                xml += &format!("<boolean name=\"{name}\" value=\"{b}\"/>");
            } else if name == "distribution" {
                toml += "distribution = \"ggx\"\n";
                xml += "<string name=\"distribution\" value=\"ggx\"/>";
            } else {
                panic!("no test value for `{name}` of {kind}, a {}", p.kind);
            }
            tested += 1;
        }
        let from_toml = materials(&format!("[materials.m]\ntype = \"{kind}\"\n{toml}"));
        let text = format!(
            "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">\
             <bsdf type=\"{kind}\">{xml}</bsdf></shape></scene>"
        );
        let scene = caustic::io::scene::mitsuba::parse(&text, Path::new("m.xml"))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(
            &from_toml[0],
            scene.material_of(&scene.objects[0]),
            "{kind}:\n{toml}\n{text}"
        );
    }
    assert!(tested > 60, "{tested} parameters tested");
}

/// TOML's name for a parameter Mitsuba names otherwise (a conductor's `reflectance`) keeps
/// working beside Mitsuba's (`specular_reflectance`); both at once are an error at the second.
#[test]
fn a_toml_alias_and_mitsubas_name_are_one_parameter() {
    let m = materials(
        "[materials.a]\ntype = \"conductor\"\nreflectance = [0.5, 0.6, 0.7]\n\
         [materials.b]\ntype = \"conductor\"\nspecular_reflectance = [0.5, 0.6, 0.7]\n",
    );
    assert_eq!(m[0], m[1]);
    let Material::Conductor(c) = &m[0] else {
        panic!("{:?}", m[0])
    };
    assert_eq!(c.reflectance, Rgb::new(0.5, 0.6, 0.7).into());
    assert_error(
        "[materials.m]\ntype = \"conductor\"\nreflectance = [1, 1, 1]\nspecular_reflectance = [1, 1, 1]\n",
        4,
        "materials.m.specular_reflectance",
        "are one parameter, given twice",
    );
}
