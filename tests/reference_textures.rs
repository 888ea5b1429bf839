//! caustic's textures against Mitsuba 3's: the images in tests/reference/textures/ evaluated
//! by Mitsuba (`texture.eval(si)` and `texture.eval_1(si)`, written to `expected.json` by
//! `tests/reference/textures.sh`) and by caustic at the same texture coordinates.
//!
//! Tolerances, by what the texels went through:
//! - `exact` (EXR, HDR, `raw` PNG, the checkerboard): 1e-5 relative, float rounding only;
//! - `srgb` (8- and 16-bit images decoded from sRGB): Mitsuba decodes with a fast
//!   approximation of the sRGB curve, caustic with the formula (IEC 61966-2-1); the two differ
//!   by at most 4e-4 relative (measured here over all 256 8-bit codes, `grey8.png`), so the
//!   bound is 5e-4 relative plus 1e-6 absolute for the darkest codes;
//! - `jpeg`: decoders may round the colour conversion differently, by one 8-bit code at
//!   most: the bound is the sRGB slope at the value times 1/255.

use caustic::color::Rgb;
use caustic::geometry::Vec2;
use caustic::texture::{
    Bitmap, BitmapOptions, Checkerboard, Texture, Textured, UvTransform, srgb_to_linear,
};
use serde_json::Value;
use std::path::Path;

fn dir() -> &'static Path {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/textures"
    ))
}

fn floats(v: &Value) -> Vec<f32> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number") as f32)
        .collect()
}

fn to_uv(v: &Value) -> UvTransform {
    if v.is_null() {
        return UvTransform::IDENTITY;
    }
    let rows: Vec<Vec<f32>> = v.as_array().unwrap().iter().map(floats).collect();
    let m: [[f32; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| rows[i][j]));
    UvTransform::from_matrix4(m)
}

fn rgb(v: &Value) -> Rgb {
    let f = floats(v);
    Rgb::new(f[0], f[1], f[2])
}

/// The largest difference allowed between `ours` and Mitsuba's `theirs`.
fn bound(tolerance: &str, theirs: f32) -> f32 {
    match tolerance {
        "exact" => 1e-5 * theirs.abs().max(1e-2),
        "srgb" => 5e-4 * theirs.abs() + 1e-6,
        "jpeg" => {
            // One 8-bit code at the encoded value: the curve's slope there times 1/255.
            let encoded = caustic::color::linear_to_srgb(theirs);
            let step = srgb_to_linear((encoded + 1.0 / 255.0).min(1.0)) - theirs;
            step.abs() * 1.01 + 1e-6
        }
        other => panic!("unknown tolerance {other}"),
    }
}

fn texture_of(case: &Value) -> Texture {
    match case["kind"].as_str().unwrap() {
        "bitmap" => {
            let options = BitmapOptions {
                filter_type: case["filter_type"].as_str().unwrap().parse().unwrap(),
                wrap_mode: case["wrap_mode"].as_str().unwrap().parse().unwrap(),
                to_uv: to_uv(&case["to_uv"]),
                raw: case["raw"].as_bool().unwrap(),
            };
            let path = dir().join(case["file"].as_str().unwrap());
            Texture::Bitmap(Bitmap::from_file(&path, &options).unwrap())
        }
        "checkerboard" => Texture::Checkerboard(Checkerboard::new(
            Textured::Constant(rgb(&case["color0"])),
            Textured::Constant(rgb(&case["color1"])),
            to_uv(&case["to_uv"]),
        )),
        other => panic!("unknown kind {other}"),
    }
}

#[test]
fn textures_agree_with_mitsuba() {
    let mut checked = 0;
    for case in &crate::support::expected_cases(dir(), 30) {
        let texture = texture_of(case);
        let tolerance = case["tolerance"].as_str().unwrap();
        let what = format!(
            "{} {} {} {} raw={} to_uv={}",
            case["kind"],
            case["file"],
            case["filter_type"],
            case["wrap_mode"],
            case["raw"],
            !case["to_uv"].is_null()
        );
        let uvs = case["uv"].as_array().unwrap();
        let colours = case["rgb"].as_array().unwrap();
        let scalars = floats(&case["scalar"]);
        for ((uv, colour), scalar) in uvs.iter().zip(colours).zip(scalars) {
            let uv = floats(uv);
            let uv = Vec2::new(uv[0], uv[1]);
            let theirs = rgb(colour);
            let ours = texture.eval_rgb(uv.into());
            for c in 0..3 {
                assert!(
                    (ours[c] - theirs[c]).abs() <= bound(tolerance, theirs[c]),
                    "{what} at {uv}: caustic {ours}, Mitsuba {theirs}"
                );
            }
            let ours = texture.eval_scalar(uv.into());
            assert!(
                (ours - scalar).abs() <= bound(tolerance, scalar),
                "{what} at {uv}: scalar caustic {ours}, Mitsuba {scalar}"
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn mitsubas_srgb_decoding_is_within_the_stated_bound_of_the_formula() {
    // grey8.png holds every 8-bit code once; Mitsuba's values at its texel centres against
    // the formula: the bound the `srgb` tolerance rests on.
    let text = std::fs::read_to_string(dir().join("expected.json")).unwrap();
    let expected: Value = serde_json::from_str(&text).unwrap();
    let case = expected["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["file"] == "grey8.png" && c["raw"] == false)
        .unwrap();
    let scalars = floats(&case["scalar"]);
    let mut worst = 0.0f32;
    for (code, &theirs) in scalars.iter().take(256).enumerate() {
        let formula = srgb_to_linear(code as f32 / 255.0);
        if code > 0 {
            worst = worst.max((theirs - formula).abs() / formula);
        }
    }
    assert!(
        worst < 4e-4,
        "Mitsuba's sRGB decoding is {worst} off the formula"
    );
}
