//! caustic's BSDFs against Mitsuba 3's own values: `bsdf.eval` (radiance and importance) and
//! `bsdf.pdf` at direction pairs in the local frame, the weights and densities of delta samples,
//! the RGB η and k of every named conductor, and wavelength:value spectra converted to RGB.
//! The expected values are in tests/reference/bsdf_values.json, written by
//! tests/reference/bsdf_values.py with Mitsuba 3.9.1 (`scalar_rgb`).
//!
//! Tolerances: 2·10⁻⁵ relative (f32 rounding through exp, sqrt and the Fresnel terms; measured
//! at most 2·10⁻⁶), except for the Beckmann distribution, whose exact Smith shadowing caustic
//! evaluates where Mitsuba evaluates a rational fit of it (0.35 % at most per G1 term, so
//! 0.7 % on f and 0.35 % on the pdf; measured at most 0.58 %).

use caustic::bsdf::{BsdfContext, Lobes, TransportMode, flip_side};
use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::material::*;
use caustic::spectrum::{NamedConductor, Spectrum, SpectrumUse};
use serde_json::Value;

fn data() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/bsdf_values.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn vec3(v: &Value) -> Vec3 {
    let a = v.as_array().unwrap();
    Vec3::new(
        a[0].as_f64().unwrap() as f32,
        a[1].as_f64().unwrap() as f32,
        a[2].as_f64().unwrap() as f32,
    )
}

fn rgb(v: &Value) -> Rgb {
    let v = vec3(v);
    Rgb::new(v.x, v.y, v.z)
}

/// A parameter of the case: a number, or an `{"type": "rgb", "value": [...]}`.
fn colour(spec: &Value, name: &str, default: f32) -> Rgb {
    match spec.get(name) {
        None => Rgb::splat(default),
        Some(Value::Number(n)) => Rgb::splat(n.as_f64().unwrap() as f32),
        Some(v) => rgb(&v["value"]),
    }
}

fn float(spec: &Value, name: &str, default: f32) -> f32 {
    spec.get(name)
        .map_or(default, |v| v.as_f64().unwrap() as f32)
}

fn ior(spec: &Value, name: &str, default: f32) -> f32 {
    match spec.get(name) {
        None => default,
        Some(Value::String(s)) => match s.as_str() {
            "water" => 1.3330,
            "bk7" => 1.5046,
            "air" => 1.000277,
            other => panic!("no IOR {other} in this test"),
        },
        Some(v) => v.as_f64().unwrap() as f32,
    }
}

fn distribution(spec: &Value) -> Microfacet {
    let kind = spec
        .get("distribution")
        .map_or(MicrofacetKind::Beckmann, |d| {
            MicrofacetKind::from_name(d.as_str().unwrap()).unwrap()
        });
    let (au, av) = if spec.get("alpha_u").is_some() {
        (float(spec, "alpha_u", 0.1), float(spec, "alpha_v", 0.1))
    } else {
        let a = float(spec, "alpha", 0.1);
        (a, a)
    };
    Microfacet {
        sample_visible: spec
            .get("sample_visible")
            .is_none_or(|v| v.as_bool().unwrap()),
        ..Microfacet::new(kind, au, av)
    }
}

fn complex_ior(spec: &Value) -> (Rgb, Rgb) {
    match spec.get("material").and_then(Value::as_str) {
        Some(name) if name != "none" => NamedConductor::find(name).unwrap().rgb(),
        _ => (colour(spec, "eta", 0.0), colour(spec, "k", 1.0)),
    }
}

/// The nested BSDFs of a case, in the order given.
fn children(spec: &Value) -> Vec<Material> {
    spec.as_object()
        .unwrap()
        .iter()
        .filter(|(_, v)| v.get("type").is_some() && v["type"] != "rgb")
        .map(|(_, v)| build(v))
        .collect()
}

/// The material a case describes, built as the Mitsuba reader builds it.
fn build(spec: &Value) -> Material {
    let has = |name: &str| spec.get(name).is_some_and(|v| v.as_f64() != Some(0.0));
    match spec["type"].as_str().unwrap() {
        "diffuse" => Material::Diffuse(Diffuse {
            reflectance: colour(spec, "reflectance", 0.5),
            two_sided: false,
        }),
        "conductor" => {
            let (eta, k) = complex_ior(spec);
            Material::Conductor(Conductor {
                reflectance: colour(spec, "specular_reflectance", 1.0),
                complex_ior: Some((eta, k)),
                two_sided: false,
            })
        }
        "roughconductor" => {
            let (eta, k) = complex_ior(spec);
            Material::RoughConductor(RoughConductor {
                distribution: distribution(spec),
                eta,
                k,
                specular_reflectance: colour(spec, "specular_reflectance", 1.0),
            })
        }
        "roughdielectric" => Material::RoughDielectric(RoughDielectric {
            distribution: distribution(spec),
            eta: ior(spec, "int_ior", 1.5046) / ior(spec, "ext_ior", 1.000277),
            specular_reflectance: colour(spec, "specular_reflectance", 1.0),
            specular_transmittance: colour(spec, "specular_transmittance", 1.0),
            absorption: Rgb::ZERO,
        }),
        "thindielectric" => Material::ThinDielectric(ThinDielectric {
            eta: ior(spec, "int_ior", 1.5046) / ior(spec, "ext_ior", 1.000277),
            specular_reflectance: colour(spec, "specular_reflectance", 1.0),
            specular_transmittance: colour(spec, "specular_transmittance", 1.0),
        }),
        "plastic" => Material::Plastic(Plastic::new(
            colour(spec, "diffuse_reflectance", 0.5),
            colour(spec, "specular_reflectance", 1.0),
            ior(spec, "int_ior", 1.49) / ior(spec, "ext_ior", 1.000277),
            spec.get("nonlinear").is_some_and(|v| v.as_bool().unwrap()),
        )),
        "roughplastic" => Material::RoughPlastic(Box::new(RoughPlastic::new(
            distribution(spec),
            colour(spec, "diffuse_reflectance", 0.5),
            colour(spec, "specular_reflectance", 1.0),
            ior(spec, "int_ior", 1.49) / ior(spec, "ext_ior", 1.000277),
            spec.get("nonlinear").is_some_and(|v| v.as_bool().unwrap()),
        ))),
        "principled" => Material::Principled(Box::new(Principled {
            base_color: colour(spec, "base_color", 0.5),
            roughness: float(spec, "roughness", 0.5),
            anisotropic: float(spec, "anisotropic", 0.0),
            metallic: float(spec, "metallic", 0.0),
            spec_trans: float(spec, "spec_trans", 0.0),
            eta: if spec.get("eta").is_some() {
                float(spec, "eta", 1.5)
            } else {
                caustic::bsdf::principled::eta_from_specular(float(spec, "specular", 0.5))
            },
            spec_tint: float(spec, "spec_tint", 0.0),
            sheen: float(spec, "sheen", 0.0),
            sheen_tint: float(spec, "sheen_tint", 0.0),
            flatness: float(spec, "flatness", 0.0),
            clearcoat: float(spec, "clearcoat", 0.0),
            clearcoat_gloss: float(spec, "clearcoat_gloss", 0.0),
            has: PrincipledParts {
                anisotropic: has("anisotropic"),
                spec_trans: has("spec_trans"),
                sheen: has("sheen"),
                sheen_tint: has("sheen_tint"),
                flatness: has("flatness"),
                spec_tint: has("spec_tint"),
                metallic: has("metallic"),
                clearcoat: has("clearcoat"),
            },
            ..Principled::default()
        })),
        "blendbsdf" => {
            let [first, second]: [Material; 2] = children(spec).try_into().unwrap();
            Material::Blend(Box::new(Blend {
                weight: float(spec, "weight", 0.5),
                first,
                second,
            }))
        }
        "mask" => {
            let [material]: [Material; 1] = children(spec).try_into().unwrap();
            Material::Mask(Box::new(Mask {
                opacity: float(spec, "opacity", 0.5),
                material,
            }))
        }
        "twosided" => {
            let mut c = children(spec);
            let front = c.remove(0);
            let back = if c.is_empty() {
                front.clone()
            } else {
                c.remove(0)
            };
            Material::TwoSided(Box::new(TwoSided { front, back }))
        }
        other => panic!("no builder for {other}"),
    }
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

/// caustic's view of Mitsuba's local directions for `material`: a two-sided material's back
/// is its flipped frame with the context saying so.
fn view(material: &Material, wo: Vec3, wi: Vec3) -> (Vec3, Vec3, bool) {
    if material.two_sided() && wo.z < 0.0 {
        (flip_side(wo), flip_side(wi), true)
    } else {
        (wo, wi, false)
    }
}

fn close(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-6
}

#[test]
fn bsdfs_evaluate_as_mitsuba_evaluates_them() {
    let data = data();
    assert_eq!(data["mitsuba"], "3.9.1");
    let mut checked = 0;
    let mut worst = Vec::new();
    for case in data["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let spec = &case["spec"];
        let material = build(spec);
        // Beckmann: G = G1·G1 is off Mitsuba's by up to 2 × 0.35 %, its pdf (one G1) by 0.35 %;
        // the rough plastic's tables integrate G1 and inherit the bound.
        let (f_tol, p_tol) = if beckmann(spec) {
            (7.5e-3, 4e-3)
        } else {
            (2e-5, 2e-5)
        };
        let mut case_worst = 0.0f32;
        for e in case["evals"].as_array().unwrap() {
            let (wo, wi, back_side) = view(&material, vec3(&e["wo"]), vec3(&e["wi"]));
            let cos = wi.z.abs();
            for (mode, key) in [
                (TransportMode::Radiance, "radiance"),
                (TransportMode::Importance, "importance"),
            ] {
                let ctx = BsdfContext {
                    mode,
                    mask: Lobes::ALL,
                    back_side,
                };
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
            let ctx = BsdfContext {
                back_side,
                ..BsdfContext::RADIANCE
            };
            let pdf = material.pdf(wo, wi, ctx);
            let want = e["pdf"].as_f64().unwrap() as f32;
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
            let ctx = BsdfContext {
                mode,
                mask: Lobes::ALL,
                back_side,
            };
            let u_lobe = s["u_lobe"].as_f64().unwrap() as f32;
            let got = material
                .sample(wo, u_lobe, (0.5, 0.5), ctx)
                .unwrap_or_else(|| panic!("{name}: no sample from {wo} at {u_lobe}"));
            assert!(got.is_delta(), "{name}: {got:?}");
            assert_eq!(got.lobe.contains(Lobes::NULL), s["null"].as_bool().unwrap());
            assert!(
                (got.wi - want_wi).length() < 1e-5,
                "{name}: {got:?} vs {want_wi}"
            );
            let weight = rgb(&s["weight"]);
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
