//! caustic's texture coordinates and tangents against Mitsuba 3's, shape by shape.
//!
//! `tests/reference/uv/expected.json` (made by `tests/reference/textures.sh`) holds, for each
//! one-shape Mitsuba scene, random rays and what Mitsuba's `ray_intersect` reports for them:
//! `t`, `uv`, `dp_du`, `dp_dv`. The scene is read here with caustic's Mitsuba reader (so the
//! reader's placement of each shape is checked too), the same rays are traced, and
//! [`SceneHit::surface`] must agree: texture coordinates within 2e-5 (1e-4 on meshes, whose
//! points are interpolated differently), tangents within 1e-4 of their length.
//! The cases include a sphere turned by its `to_world`, an OBJ with `flip_tex_coords = false`
//! and a shape group placed by an instance.

use crate::support::json_vec3 as vec3;
use caustic::geometry::shape::Shape;
use caustic::geometry::{Ray, Vec2};
use caustic::scene::Scene;
use serde_json::Value;
use std::path::Path;

fn dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/uv"))
}

fn scene_of(case: &Value) -> Scene {
    let name = case["name"].as_str().unwrap();
    let xml = case["xml"].as_str().unwrap();
    caustic::io::scene::mitsuba::parse(xml, &dir().join(format!("{name}.xml")))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The difference of two texture coordinates, periodic ones taken modulo 1 (a hit on a seam
/// may be reported at u = 0 by one and u = 1 by the other).
fn uv_gap(a: Vec2, b: Vec2) -> f32 {
    let d = a - b;
    let wrap = |x: f32| if x.abs() > 0.5 { x - x.round() } else { x };
    Vec2::new(wrap(d.x), wrap(d.y)).length()
}

#[test]
fn shapes_are_parameterised_as_mitsuba_does() {
    for case in &crate::support::expected_cases(dir(), 14) {
        let name = case["name"].as_str().unwrap();
        let scene = scene_of(case);
        let mesh = matches!(scene.objects[0].shape, Shape::Mesh(_) | Shape::Instance(_));
        let uv_tolerance = if mesh { 1e-4 } else { 2e-5 };
        let hits = case["hits"].as_array().unwrap();
        assert!(hits.len() >= 50, "{name}");
        for h in hits {
            let ray = Ray::new(vec3(&h["o"]), vec3(&h["d"]).normalize());
            let t = h["t"].as_f64().unwrap() as f32;
            let hit = scene
                .intersect(&ray, f32::INFINITY)
                .unwrap_or_else(|| panic!("{name}: caustic misses the ray Mitsuba hits at {t}"));
            assert!(
                (hit.hit.t - t).abs() < 1e-4 * (1.0 + t),
                "{name}: t {} vs {t}",
                hit.hit.t
            );
            let s = hit.surface();
            let uv = h["uv"].as_array().unwrap();
            let uv = Vec2::new(
                uv[0].as_f64().unwrap() as f32,
                uv[1].as_f64().unwrap() as f32,
            );
            assert!(
                uv_gap(s.uv, uv) < uv_tolerance,
                "{name}: uv {} vs Mitsuba's {uv}",
                s.uv
            );
            for (what, ours, theirs) in [
                ("dp_du", s.dpdu, vec3(&h["dp_du"])),
                ("dp_dv", s.dpdv, vec3(&h["dp_dv"])),
            ] {
                assert!(
                    (ours - theirs).length() <= 1e-4 * theirs.length() + 1e-5,
                    "{name}: {what} {ours} vs Mitsuba's {theirs} at uv {uv}"
                );
            }
        }
    }
}
