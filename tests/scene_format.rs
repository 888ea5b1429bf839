//! The TOML format's physically based parts: materials, lights, emitters, flat shapes, meshes.

use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::geometry::shape::Shape;
use caustic::io::scene::toml::parse;
use caustic::light::Light;
use caustic::material::Material;
use caustic::scene::Integrator;
use std::path::Path;

const SCENE: &str = r#"
[camera]
position = [0, 1, 5]
look_at = [0, 0, 0]

[render]
integrator = "photon-mapping"
global_map = false
global_photons = 1000
final_gather_rays = 2
photon_aiming = false

[[lights]]
type = "point"
position = [0, 4, 0]
intensity = [10, 20, 30]

[[lights]]
type = "spot"
position = [0, 4, 0]
look_at = [0, 0, 0]
intensity = [5, 5, 5]
cutoff_angle = 30
beam_width = 20

[materials.white]
type = "diffuse"
reflectance = [0.8, 0.7, 0.6]
two_sided = true

[materials.glass]
type = "dielectric"
int_ior = 1.33
absorption = [0.1, 0.0, 0.2]

[materials.mirror]
type = "conductor"
reflectance = [0.9, 0.9, 0.5]

[[shapes]]
type = "rectangle"
size = [4, 2, 1]
transform = { rotate = [90, 0, 0], translate = [0, 3, 0] }
material = "white"
emission = [2, 2, 2]

[[shapes]]
type = "disk"
radius = 0.5
material = "mirror"

[[shapes]]
type = "mesh"
file = "tri.obj"
transform = { translate = [0, 0, -1] }
material = "glass"
"#;

#[test]
fn physically_based_scene_reads_every_part() {
    let dir = std::env::temp_dir().join(format!("caustic-scene-format-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    crate::support::write_in(&dir, "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let file = dir.join("scene.toml");
    let scene = parse(SCENE, &file).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();

    assert_eq!(scene.settings.integrator, Integrator::PhotonMapping);
    assert!(!scene.settings.global_map);
    assert!(!scene.settings.photon_aiming);
    assert_eq!(scene.settings.global_photons, 1000);
    assert_eq!(scene.settings.final_gather_rays, 2);

    // Two lights given, plus the area light of the emitting rectangle.
    assert_eq!(scene.lights.len(), 3);
    let Light::Point(point) = &scene.lights[0] else {
        panic!("a point light")
    };
    assert_eq!(point.intensity, Rgb::new(10.0, 20.0, 30.0));
    let Light::Spot(spot) = &scene.lights[1] else {
        panic!("a spot light")
    };
    assert!((spot.frame.n - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-6);
    assert!((spot.cutoff - 30f32.to_radians()).abs() < 1e-6);
    assert!((spot.beam_width - 20f32.to_radians()).abs() < 1e-6);
    let Light::Area(area) = &scene.lights[2] else {
        panic!("an area light")
    };
    assert_eq!(area.object, 0);
    assert_eq!(area.radiance, Rgb::splat(2.0).into());

    // The rectangle: 4 × 2, turned to face down from y = 3.
    let rect = &scene.objects[0].shape;
    assert!((rect.area().unwrap() - 8.0).abs() < 1e-4);
    let (p, n) = rect.sample(0.3, 0.7).unwrap();
    assert!((p.y - 3.0).abs() < 1e-5);
    assert!((n - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-5, "{n:?}");
    assert!(matches!(scene.objects[1].shape, Shape::Disk(_)));
    assert!((scene.objects[1].shape.area().unwrap() - std::f32::consts::PI * 0.25).abs() < 1e-5);
    assert!(matches!(scene.objects[2].shape, Shape::Mesh(_)));
    assert!((scene.objects[2].shape.area().unwrap() - 0.5).abs() < 1e-5);

    match &scene.materials[scene.objects[0].material] {
        Material::Diffuse(d) => {
            assert_eq!(d.reflectance, Rgb::new(0.8, 0.7, 0.6).into());
            assert!(d.two_sided);
        }
        other => panic!("{other:?}"),
    }
    match &scene.materials[scene.objects[2].material] {
        Material::Dielectric(d) => {
            assert_eq!((d.int_ior, d.ext_ior), (1.33, 1.0));
            assert_eq!(d.absorption, Rgb::new(0.1, 0.0, 0.2));
        }
        other => panic!("{other:?}"),
    }
    match &scene.materials[scene.objects[1].material] {
        Material::Conductor(c) => assert_eq!(c.reflectance, Rgb::new(0.9, 0.9, 0.5).into()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_missing_mesh_file_is_located_at_its_field() {
    let text = SCENE.replace("tri.obj", "missing.obj");
    let e = parse(&text, Path::new("nowhere/scene.toml")).unwrap_err();
    assert_eq!(e.field, "shapes[2].file");
    assert!(e.message.contains("cannot load the mesh"), "{e}");
    let line = text
        .lines()
        .position(|l| l.contains("missing.obj"))
        .unwrap()
        + 1;
    assert_eq!(e.line, line);
}

#[test]
fn energy_and_intensity_together_are_refused() {
    let text = SCENE.replace(
        "intensity = [10, 20, 30]",
        "intensity = [1, 1, 1]\nenergy = 3",
    );
    let e = parse(&text, Path::new("s.toml")).unwrap_err();
    assert!(e.message.contains("not both"), "{e}");
}
