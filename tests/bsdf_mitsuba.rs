//! caustic's BSDFs against Mitsuba 3's own values: `bsdf.eval` (radiance and importance) and
//! `bsdf.pdf` at direction pairs in the local frame, the weights and densities of delta samples,
//! the RGB η and k of every named conductor, and wavelength:value spectra converted to RGB.
//! The expected values are in tests/reference/bsdf_values.json, written by
//! tests/reference/bsdf_values.py with Mitsuba 3.9.1 (`scalar_rgb`); the materials are read by
//! caustic's Mitsuba reader from the same parameters, so the reader is checked with them.
//!
//! Tolerances: 2·10⁻⁵ relative (f32 rounding through exp, sqrt and the Fresnel terms; measured
//! at most 2·10⁻⁶), except for the Beckmann distribution, whose exact Smith shadowing caustic
//! evaluates where Mitsuba evaluates a rational fit of it (0.35 % at most per G1 term, so
//! 0.7 % on f and 0.35 % on the pdf; measured at most 0.58 %), and for textures read from 8-
//! and 16-bit images, which Mitsuba decodes from sRGB approximately (5·10⁻⁴ more).

use crate::support::json_vec3 as vec3;
use caustic::bsdf::{BsdfContext, Lobes, LocalSurface, TransportMode, Uniforms, flip_side};
use caustic::color::Rgb;
use caustic::geometry::{Vec2, Vec3};
use caustic::material::Material;
use caustic::spectrum::{NamedConductor, Spectrum, SpectrumUse};
use serde_json::Value;
use std::path::Path;

fn data() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/bsdf_values.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn rgb(v: &Value) -> Rgb {
    let v = vec3(v);
    Rgb::new(v.x, v.y, v.z)
}

/// The `<bsdf>` element a case's parameters describe, written as a Mitsuba scene writes it.
fn xml(spec: &Value, name: &str) -> String {
    let obj = spec.as_object().unwrap();
    let kind = obj["type"].as_str().unwrap();
    let tag = if ["bitmap", "checkerboard"].contains(&kind) {
        "texture"
    } else {
        "bsdf"
    };
    let mut out = format!(
        "<{tag} type=\"{kind}\"{}>",
        if name.is_empty() {
            String::new()
        } else {
            format!(" name=\"{name}\"")
        }
    );
    for (key, value) in obj {
        match value {
            Value::String(v) if key == "type" => {
                let _ = v;
            }
            Value::String(v) => out += &format!("<string name=\"{key}\" value=\"{v}\"/>"),
            Value::Bool(b) => out += &format!("<boolean name=\"{key}\" value=\"{b}\"/>"),
            Value::Number(n) => out += &format!("<float name=\"{key}\" value=\"{n}\"/>"),
            Value::Object(o) if o["type"] == "rgb" => {
                let v: Vec<String> = o["value"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.to_string())
                    .collect();
                out += &format!("<rgb name=\"{key}\" value=\"{}\"/>", v.join(", "));
            }
            Value::Object(_) => out += &xml(value, key),
            other => panic!("no XML for {other}"),
        }
    }
    out + &format!("</{tag}>")
}

/// The material a case describes, read by caustic's Mitsuba reader from a scene that puts it
/// on a sphere.
fn build(spec: &Value) -> Material {
    let scene = format!(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">{}</shape></scene>",
        xml(spec, "")
    );
    // As if the file were in tests/reference/, where the texture files of the cases are.
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference"));
    let scene = caustic::io::scene::mitsuba::parse(&scene, &dir.join("bsdf_case.xml"))
        .unwrap_or_else(|e| panic!("{e}\n{scene}"));
    let object = &scene.objects[0];
    scene.material_of(object).clone()
}

/// Whether the case is built on the Beckmann distribution (whose exact shadowing caustic uses
/// where Mitsuba evaluates a rational fit of it, < 0.35 % off per G1 term).
fn beckmann(spec: &Value) -> bool {
    let t = spec["type"].as_str().unwrap();
    let micro = ["roughconductor", "roughdielectric", "roughplastic"].contains(&t);
    (micro && spec.get("distribution").is_none_or(|d| d == "beckmann"))
        || spec
            .as_object()
            .unwrap()
            .values()
            .any(|v| v.get("type").is_some() && v["type"] != "rgb" && beckmann(v))
}

/// Whether the case looks up an 8- or 16-bit image, whose texels Mitsuba decodes from sRGB
/// with an approximation of the curve and keeps as half floats: up to 5·10⁻⁴ relative from
/// caustic's exact decoding (measured in tests/reference_textures.rs).
fn srgb_image(spec: &Value) -> bool {
    spec.as_object().unwrap().iter().any(|(k, v)| {
        (k == "filename" && v.as_str().is_some_and(|f| !f.ends_with(".exr")))
            || (v.is_object() && srgb_image(v))
    })
}

/// caustic's view of Mitsuba's local directions for `material`: a two-sided material's back
/// is its flipped frame with the context saying so.
fn view(material: &Material, wo: Vec3, wi: Vec3) -> (Vec3, Vec3, bool) {
    if material.two_sided() && wo.z < 0.0 {
        (flip_side(wo), flip_side(wi), true)
    } else {
        (wo, wi, false)
    }
}

/// The texture coordinates a value was taken at (Mitsuba's `si.uv`).
fn uv_of(e: &Value) -> Vec2 {
    e.get("uv").map_or(Vec2::new(0.5, 0.5), |uv| {
        Vec2::new(
            uv[0].as_f64().unwrap() as f32,
            uv[1].as_f64().unwrap() as f32,
        )
    })
}

/// The surface derivatives every case was evaluated with (Mitsuba's `si.dp_du`, `si.dp_dv`,
/// in its identity shading frame, whose normal is the geometric one).
fn surface_of(data: &Value) -> LocalSurface {
    LocalSurface {
        dpdu: vec3(&data["surface"]["dp_du"]),
        dpdv: vec3(&data["surface"]["dp_dv"]),
        ng: Vec3::Z,
    }
}

/// Whether a pair lies on the edge of the thin principled's specular transmission, where its
/// facet side test (`wi · wh < 0`, `wh` the half vector of `wo` and `wi` mirrored up) is 0
/// analytically and its outcome, and whether the lobe counts, is decided by the rounding of
/// the directions (the JSON's are rounded to 8 digits from Mitsuba's): the grid's pair from
/// normal incidence to 120° is one (`cos 30° = 2 cos 60° cos 30°`).
fn thin_transmission_on_edge(wo: Vec3, wi: Vec3) -> bool {
    let (o, i) = if wo.z < 0.0 { (-wo, -wi) } else { (wo, wi) };
    if i.z >= 0.0 {
        return false;
    }
    let wh = (o + Vec3::new(i.x, i.y, -i.z)).normalize();
    i.dot(wh).abs() < 1e-5
}

fn close(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-6
}

#[test]
fn bsdfs_evaluate_as_mitsuba_evaluates_them() {
    let data = data();
    assert_eq!(data["mitsuba"], "3.9.1");
    let surface = surface_of(&data);
    // The context of a recorded evaluation or sample `v`, every lobe on.
    let context = |mode, back_side, v: &Value| BsdfContext {
        mode,
        mask: Lobes::ALL,
        back_side,
        at: uv_of(v).into(),
        surface,
    };
    let mut checked = 0;
    let mut worst = Vec::new();
    for case in data["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let spec = &case["spec"];
        let material = build(spec);
        // Beckmann: G = G1·G1 is off Mitsuba's by up to 2 × 0.35 %, its pdf (one G1) by 0.35 %;
        // the rough plastic's tables integrate G1 and inherit the bound.
        let (mut f_tol, mut p_tol) = if beckmann(spec) {
            (7.5e-3, 4e-3)
        } else {
            (2e-5, 2e-5)
        };
        if srgb_image(spec) {
            f_tol += 5e-4;
            p_tol += 5e-4;
        }
        let mut case_worst = 0.0f32;
        let mut on_edge = 0;
        for e in case["evals"].as_array().unwrap() {
            let (wo, wi, back_side) = view(&material, vec3(&e["wo"]), vec3(&e["wi"]));
            if spec["type"] == "principledthin" && thin_transmission_on_edge(wo, wi) {
                on_edge += 1;
                continue;
            }
            let cos = wi.z.abs();
            for (mode, key) in [
                (TransportMode::Radiance, "radiance"),
                (TransportMode::Importance, "importance"),
            ] {
                let ctx = context(mode, back_side, e);
                let ours = material.eval(wo, wi, ctx) * cos;
                let theirs = rgb(&e[key]);
                for c in 0..3 {
                    let (a, b) = (ours[c], theirs[c]);
                    if b.abs() > 1e-6 {
                        case_worst = case_worst.max((a / b - 1.0).abs());
                    }
                    assert!(
                        close(a, b, f_tol),
                        "{name} {key}: f·cos({wo}, {wi}) = {ours}, Mitsuba {theirs}"
                    );
                }
            }
            let ctx = context(TransportMode::Radiance, back_side, e);
            let pdf = material.pdf(wo, wi, ctx);
            let mut want = e["pdf"].as_f64().unwrap() as f32;
            // Seen from inside, an opaque principled (no `spec_trans`) is black and Mitsuba's
            // sampler draws nothing, but its pdf answers for the main reflection; caustic's
            // pdf follows its sampler there.
            if spec["type"] == "principled" && spec.get("spec_trans").is_none() && wo.z < 0.0 {
                want = 0.0;
            }
            assert!(
                close(pdf, want, p_tol),
                "{name}: pdf({wo}, {wi}) = {pdf}, Mitsuba {want}"
            );
            checked += 1;
        }
        for s in case["samples"].as_array().unwrap() {
            let (wo, want_wi, back_side) = view(&material, vec3(&s["wo"]), vec3(&s["wi"]));
            let mode = if s["mode"] == "radiance" {
                TransportMode::Radiance
            } else {
                TransportMode::Importance
            };
            let ctx = context(mode, back_side, s);
            let u_lobe = s["u_lobe"].as_f64().unwrap() as f32;
            let u = Uniforms {
                lobe: u_lobe,
                dir: (0.5, 0.5),
            };
            let sampled = material.sample(wo, u, ctx);
            let weight = rgb(&s["weight"]);
            // Mitsuba masks a sample a bump map bends below the surface by a zero weight;
            // caustic draws none.
            if weight.max_element() == 0.0 {
                assert!(
                    sampled.is_none_or(|g| g.weight.max_element() == 0.0),
                    "{name}: {sampled:?}, Mitsuba none"
                );
                checked += 1;
                continue;
            }
            let got = sampled.unwrap_or_else(|| panic!("{name}: no sample from {wo} at {u_lobe}"));
            assert!(got.is_delta(), "{name}: {got:?}");
            assert_eq!(got.lobe.contains(Lobes::NULL), s["null"].as_bool().unwrap());
            assert!(
                (got.wi - want_wi).length() < 1e-5,
                "{name}: {got:?} vs {want_wi}"
            );
            assert!(
                (got.weight - weight).abs().max_element() <= 2e-4 * weight.max_element() + 1e-6,
                "{name} {mode:?}: weight {} vs Mitsuba {weight}",
                got.weight
            );
            let pdf = s["pdf"].as_f64().unwrap() as f32;
            assert!(
                close(got.pdf, pdf, 2e-4),
                "{name}: pdf {} vs {pdf}",
                got.pdf
            );
            checked += 1;
        }
        // The grid's pair from normal incidence to 120° is the one on the edge.
        assert!(on_edge <= 1, "{name}: {on_edge} pairs on the edge");
        worst.push(format!("{name}: {case_worst:.1e}"));
    }
    eprintln!(
        "largest relative difference of f per case:\n  {}",
        worst.join("\n  ")
    );
    assert!(checked > 1000, "{checked}");
}

#[test]
fn named_conductors_have_mitsubas_rgb_indices() {
    let data = data();
    let named = data["named_conductors"].as_object().unwrap();
    assert_eq!(named.len(), NamedConductor::names().count());
    for (name, want) in named {
        let (eta, k) = NamedConductor::find(name).unwrap().rgb();
        for (ours, theirs) in [(eta, rgb(&want["eta"])), (k, rgb(&want["k"]))] {
            assert!(
                (ours - theirs).abs().max_element() <= 1e-5 * theirs.max_element() + 1e-6,
                "{name}: {ours} vs Mitsuba {theirs}"
            );
        }
    }
}

#[test]
fn spectra_convert_as_mitsubas_reader_converts_them() {
    let data = data();
    let spectra = &data["spectra"];
    for s in spectra["lists"].as_array().unwrap() {
        let spectrum = Spectrum::parse(s["value"].as_str().unwrap()).unwrap();
        for (usage, key) in [
            (SpectrumUse::Reflectance, "reflectance"),
            (SpectrumUse::Unbounded, "unbounded"),
            (SpectrumUse::Emission, "emission"),
        ] {
            let ours = spectrum.to_rgb(usage);
            let theirs = rgb(&s[key]);
            assert!(
                (ours - theirs).abs().max_element() <= 1e-5 * theirs.max_element() + 1e-6,
                "{} as {key}: {ours} vs Mitsuba {theirs}",
                s["value"]
            );
        }
    }
    let three = Spectrum::Uniform(3.0).to_rgb(SpectrumUse::Emission);
    let theirs = rgb(&spectra["uniform_emission_3"]);
    assert!(
        (three - theirs).abs().max_element() < 1e-5,
        "{three} vs {theirs}"
    );
}
